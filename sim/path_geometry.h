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

}  // namespace uwb::sim
