#include "sim/robot.h"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <cstdio>
#include <functional>

#include "core/error.h"
#include "core/input_file.h"
#include "sim/scene.h"

namespace uwb::sim {
namespace {

Eigen::Isometry3d ToIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() << pose.position.x, pose.position.y, pose.position.z;
  X.linear() = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  return X;
}

// Converts a URDF geometry to a RobotShape; returns false for meshes (cannot be ray-cast here).
bool ToShape(const urdf::GeometrySharedPtr& geometry, RobotShape* shape) {
  if (!geometry) return false;
  switch (geometry->type) {
    case urdf::Geometry::BOX: {
      const auto* box = static_cast<const urdf::Box*>(geometry.get());
      shape->kind = RobotShape::Kind::kBox;
      shape->size_m << box->dim.x, box->dim.y, box->dim.z;
      return true;
    }
    case urdf::Geometry::CYLINDER: {
      const auto* cyl = static_cast<const urdf::Cylinder*>(geometry.get());
      shape->kind = RobotShape::Kind::kCylinder;
      shape->size_m << cyl->radius, cyl->radius, cyl->length;
      return true;
    }
    case urdf::Geometry::SPHERE: {
      const auto* sphere = static_cast<const urdf::Sphere*>(geometry.get());
      shape->kind = RobotShape::Kind::kSphere;
      shape->size_m.setConstant(sphere->radius);
      return true;
    }
    default:
      return false;
  }
}

}  // namespace

std::string DefaultRobotPath() { return DataDir() + "/robots/diff_drive.urdf"; }

Eigen::Isometry3d BasePose(const Eigen::Vector2d& p_W, double yaw_rad) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() << p_W.x(), p_W.y(), 0.0;
  X.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return X;
}

RobotModel LoadRobot(const std::string& urdf_path, const std::string& tag_link) {
  const std::string text = core::ReadConfigFile(urdf_path, "cannot open URDF file");
  // urdfdom logs its findings to stderr through console_bridge; a bad file comes back as a null model and
  // is reported below in one line, so its own lines are silenced.
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(text);
  if (!model) core::ThrowInputError(urdf_path, "not a valid URDF (urdfdom could not parse it)");
  if (!model->getRoot()) core::ThrowInputError(urdf_path, "URDF has no root link");

  RobotModel robot;
  robot.name = model->getName();
  robot.source = urdf_path;
  robot.base_link = model->getRoot()->name;
  robot.tag_link = tag_link;

  bool tag_found = false;
  int skipped_meshes = 0;
  std::function<void(const urdf::LinkConstSharedPtr&, const Eigen::Isometry3d&)> visit =
      [&](const urdf::LinkConstSharedPtr& link, const Eigen::Isometry3d& X_RL) {
        if (link->name == tag_link) {
          tag_found = true;
          robot.X_RT = X_RL;
        }
        for (const auto& collision : link->collision_array) {
          RobotShape shape;
          shape.link = link->name;
          if (!ToShape(collision->geometry, &shape)) {
            ++skipped_meshes;
            continue;
          }
          shape.X_RS = X_RL * ToIsometry(collision->origin);
          // The tag's own housing must not shadow the tag.
          if (link->name != tag_link) robot.collision.push_back(shape);
        }
        for (const auto& visual : link->visual_array) {
          RobotShape shape;
          shape.link = link->name;
          if (!ToShape(visual->geometry, &shape)) continue;
          shape.X_RS = X_RL * ToIsometry(visual->origin);
          if (visual->material) {
            const urdf::Color& c = visual->material->color;
            shape.rgba << c.r, c.g, c.b, c.a;
          }
          robot.visual.push_back(shape);
        }
        for (const auto& joint : link->child_joints) {
          const urdf::LinkConstSharedPtr child = model->getLink(joint->child_link_name);
          if (child) visit(child, X_RL * ToIsometry(joint->parent_to_joint_origin_transform));
        }
      };
  visit(model->getRoot(), Eigen::Isometry3d::Identity());

  if (!tag_found) {
    std::string names;
    for (const auto& [name, link] : model->links_) names += (names.empty() ? "" : ", ") + name;
    core::ThrowInputError(urdf_path, "tag_link: no link named '" + tag_link + "', expected one of: " + names);
  }
  if (skipped_meshes > 0) {
    std::fprintf(stderr, "uwbsim: warning: %s: %d mesh collision geometries skipped (only box, cylinder and sphere are ray-cast)\n",
                 urdf_path.c_str(), skipped_meshes);
  }
  return robot;
}

}  // namespace uwb::sim
