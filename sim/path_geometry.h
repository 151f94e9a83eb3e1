#pragma once
// Ray-path geometry between a tag and one anchor: the input of the channel model. Plain data, no Bullet.
#include <Eigen/Core>
#include <vector>

namespace uwb::sim {

// One solid crossed by a straight path.
struct Crossing {
  int material_index = -1;  // index into the scene's material table
  double thickness_m = 0.0; // length of the path inside the solid, metres
  bool dynamic = false;     // a person (moving obstacle) rather than a wall or static obstacle
};

// The straight tag-to-anchor path.
struct DirectPath {
  double length_m = 0.0;            // geometric distance tag-anchor, metres
  std::vector<Crossing> crossings;  // solids crossed, in order from the tag
};

// A single-bounce specular reflection (image method), both legs checked clear with rays.
struct ReflectedPath {
  double length_m = 0.0;        // tag -> bounce point -> anchor, metres
  int material_index = -1;      // material of the reflecting face
  Eigen::Vector3d p_WBounce = Eigen::Vector3d::Zero();  // bounce point in the world frame
};

// A path diffracted around one vertical edge of a box wall or obstacle (a box corner, a door jamb): tag ->
// the point on the edge that makes the path shortest -> anchor, both legs checked clear with rays. The
// channel model turns the geometry into a loss with the ITU-R P.526 single knife-edge (sim/README.md).
struct DiffractedPath {
  double length_m = 0.0;   // tag -> edge point -> anchor, metres
  double d1_m = 0.0;       // tag -> edge point, metres
  double d2_m = 0.0;       // edge point -> anchor, metres
  double excess_m = 0.0;   // length_m minus the straight tag-anchor distance, metres (>= 0)
  Eigen::Vector3d p_WEdge = Eigen::Vector3d::Zero();  // diffraction point on the edge, world frame
};

}  // namespace uwb::sim
