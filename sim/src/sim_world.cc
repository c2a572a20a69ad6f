#include "sim_world.h"

#include "nbv/core/pose6.h"

#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "nbv/core/check.h"

namespace nbv::sim::internal {
namespace {

// ER-1 body (Player's footprint about 0.425 x 0.25 m), a box kept just off the ground so
// that only its wheels (the commanded twist) move it.
constexpr double kRobotLength = 0.425, kRobotWidth = 0.25, kRobotHeight = 0.25;
constexpr double kRobotClearance = 0.01;
constexpr double kRobotMass = 15.0;
constexpr double kWheelAccel = 1.0;  // m/s^2, motor acceleration limit

btTransform ToBt(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d R = X.linear();
  btMatrix3x3 basis(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1),
                    R(2, 2));
  const Eigen::Vector3d p = X.translation();
  return btTransform(basis, btVector3(p.x(), p.y(), p.z()));
}

Eigen::Isometry3d FromBt(const btTransform& T) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const btMatrix3x3& B = T.getBasis();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = B[r][c];
  const btVector3& o = T.getOrigin();
  X.translation() = Eigen::Vector3d(o.x(), o.y(), o.z());
  return X;
}

Eigen::Isometry3d PlanarToX(double x, double y, double yaw, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

RingFollowerOptions FollowerOptions(const SimOptions& o) {
  RingFollowerOptions f;
  f.ring_radius_m = o.ring_radius_m;
  f.axle_length_m = o.axle_length_m;
  f.max_wheel_speed_mps = o.max_wheel_speed_mps;
  return f;
}

std::uint64_t SubSeed(std::uint64_t seed, std::uint64_t stream) {
  std::seed_seq seq{static_cast<unsigned>(seed), static_cast<unsigned>(seed >> 32),
                    static_cast<unsigned>(stream)};
  std::mt19937_64 engine(seq);
  return engine();
}

}  // namespace

struct SimWorld::Bullet {
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &configuration};

  btStaticPlaneShape ground_shape{btVector3(0, 0, 1), 0};
  std::unique_ptr<btCylinderShapeZ> turntable_shape;
  std::unique_ptr<btBoxShape> object_shape;
  btBoxShape robot_shape{btVector3(kRobotLength / 2, kRobotWidth / 2, kRobotHeight / 2)};
  std::unique_ptr<btDefaultMotionState> ground_state, turntable_state, object_state, robot_state;
  std::unique_ptr<btRigidBody> ground, turntable, object, robot;
  Eigen::Isometry3d X_TO_center = Eigen::Isometry3d::Identity();  // object box centre in T
  double turntable_height = 0.0;

  ~Bullet() {
    for (btRigidBody* body : {robot.get(), object.get(), turntable.get(), ground.get()}) {
      if (body != nullptr) world.removeRigidBody(body);
    }
  }

  std::unique_ptr<btRigidBody> MakeKinematic(btCollisionShape* shape,
                                             std::unique_ptr<btDefaultMotionState>* state,
                                             const btTransform& pose) {
    *state = std::make_unique<btDefaultMotionState>(pose);
    btRigidBody::btRigidBodyConstructionInfo info(0, state->get(), shape);
    info.m_friction = 0.8;
    auto body = std::make_unique<btRigidBody>(info);
    body->setCollisionFlags(body->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
    body->setActivationState(DISABLE_DEACTIVATION);
    world.addRigidBody(body.get());
    return body;
  }
};

SimWorld::SimWorld(const SimOptions& options)
    : options_(options),
      bullet_(std::make_unique<Bullet>()),
      follower_(FollowerOptions(options)),
      odometry_engine_(SubSeed(options.seed, 1)) {
  options_.Validate();
  const ModelSpec& model = options_.model_set.models[options_.true_model_index];
  Bullet& b = *bullet_;
  b.world.setGravity(btVector3(0, 0, -9.81));
  b.ground_state = std::make_unique<btDefaultMotionState>();
  b.ground = std::make_unique<btRigidBody>(
      btRigidBody::btRigidBodyConstructionInfo(0, b.ground_state.get(), &b.ground_shape));
  b.world.addRigidBody(b.ground.get());

  b.turntable_height = options_.base_height_m;
  b.turntable_shape = std::make_unique<btCylinderShapeZ>(
      btVector3(options_.base_radius_m, options_.base_radius_m, options_.base_height_m / 2));
  b.object_shape = std::make_unique<btBoxShape>(
      btVector3(model.size_m.x() / 2, model.size_m.y() / 2, model.size_m.z() / 2));
  b.X_TO_center = options_.X_TO * Eigen::Translation3d(0, 0, model.size_m.z() / 2);

  PlanarPose start{options_.base_position_W.x(), options_.base_position_W.y(),
                   options_.base_yaw_rad};
  const double yaw_TO = std::atan2(options_.X_TO.linear()(1, 0), options_.X_TO.linear()(0, 0));
  operator_ = std::make_unique<OperatorPolicy>(
      options_.operator_policy, start,
      model.distinguishing_normal_O.value_or(Eigen::Vector3d::Zero()), yaw_TO,
      SubSeed(options_.seed, 2));
  b.turntable = b.MakeKinematic(b.turntable_shape.get(), &b.turntable_state, ToBt(X_WT() *
                                Eigen::Translation3d(0, 0, -options_.base_height_m / 2)));
  b.object = b.MakeKinematic(b.object_shape.get(), &b.object_state, ToBt(X_WT() * b.X_TO_center));

  // The robot: on the ring at the start angle, x_B tangent (counter-clockwise), so that its
  // camera (looking along +y_B) faces the ring centre.
  const double a = options_.robot_start_angle_rad;
  const double R = options_.ring_radius_m;
  const Eigen::Isometry3d X_WB0 =
      PlanarToX(R * std::cos(a), R * std::sin(a), a + std::numbers::pi / 2, 0.0);
  b.robot_state = std::make_unique<btDefaultMotionState>(
      ToBt(X_WB0 * Eigen::Translation3d(0, 0, kRobotClearance + kRobotHeight / 2)));
  btVector3 inertia(0, 0, 0);
  b.robot_shape.calculateLocalInertia(kRobotMass, inertia);
  btRigidBody::btRigidBodyConstructionInfo info(kRobotMass, b.robot_state.get(), &b.robot_shape,
                                                inertia);
  info.m_friction = 0.5;
  b.robot = std::make_unique<btRigidBody>(info);
  b.robot->setActivationState(DISABLE_DEACTIVATION);
  b.robot->setLinearFactor(btVector3(1, 1, 0));   // planar: no falling, no tipping
  b.robot->setAngularFactor(btVector3(0, 0, 1));
  b.robot->setGravity(btVector3(0, 0, 0));
  b.world.addRigidBody(b.robot.get());

  steps_per_control_ = std::max(
      1, static_cast<int>(std::lround(options_.control_period_s / options_.physics_step_s)));
  // Odometry starts at the true pose (the robot is told where it starts).
  odo_x_ = X_WB0.translation().x();
  odo_y_ = X_WB0.translation().y();
  odo_yaw_ = a + std::numbers::pi / 2;
  odo_ring_angle_ = a;
  std::normal_distribution<double> scale(0.0, options_.odometry.scale_sigma);
  scale_left_ = options_.odometry.scale_sigma > 0 ? scale(odometry_engine_) : 0.0;
  scale_right_ = options_.odometry.scale_sigma > 0 ? scale(odometry_engine_) : 0.0;
}

SimWorld::~SimWorld() = default;

void SimWorld::StartAction(const RingAction& action) { follower_.Start(action); }

void SimWorld::StopMotors() {
  follower_.Cancel();
  command_left_ = command_right_ = 0.0;
}

Eigen::Isometry3d SimWorld::X_WB() const {
  btTransform T;
  bullet_->robot_state->getWorldTransform(T);
  Eigen::Isometry3d X = FromBt(T);
  X.translation().z() = 0.0;
  return X;
}

Eigen::Isometry3d SimWorld::X_WT() const {
  const PlanarPose& p = operator_->pose();
  return PlanarToX(p.x, p.y, p.yaw, options_.base_height_m);
}

Eigen::Isometry3d SimWorld::X_WO() const { return X_WT() * options_.X_TO; }

Odometry SimWorld::odometry() const {
  Odometry o;
  o.stamp_s = time_s();
  o.ring_angle_rad = odo_ring_angle_;
  o.X_WB = PlanarToX(odo_x_, odo_y_, odo_yaw_, 0.0);
  o.left_wheel_m = odo_left_m_;
  o.right_wheel_m = odo_right_m_;
  return o;
}

void SimWorld::Step() {
  const double dt = options_.physics_step_s;
  const double t = time_s();
  Bullet& b = *bullet_;

  // The operator moves the turntable (and the object on it).
  const Eigen::Isometry3d X_WB_now = X_WB();
  operator_->Step(t, dt, X_WB_now.translation().head<2>());
  b.turntable_state->setWorldTransform(
      ToBt(X_WT() * Eigen::Translation3d(0, 0, -options_.base_height_m / 2)));
  b.object_state->setWorldTransform(ToBt(X_WT() * b.X_TO_center));

  // The ring follower, at its control period, from odometry (as on hardware) or truth.
  if (steps_ % steps_per_control_ == 0 && follower_.active()) {
    const WheelCommand command =
        follower_.Step(options_.follow_true_pose ? X_WB_now : odometry().X_WB);
    command_left_ = command.left_mps;
    command_right_ = command.right_mps;
  } else if (!follower_.active()) {
    command_left_ = command_right_ = 0.0;
  }

  // Wheel motors: velocity control with an acceleration limit.
  const double dv = kWheelAccel * dt;
  motor_left_ += std::clamp(command_left_ - motor_left_, -dv, dv);
  motor_right_ += std::clamp(command_right_ - motor_right_, -dv, dv);

  // Slip: the ground moves less than the motor turned.
  const OdometryNoiseOptions& noise = options_.odometry;
  if (t >= next_slip_change_s_) {
    std::normal_distribution<double> slip(noise.slip_mean, noise.slip_sigma);
    auto draw = [&] {
      return noise.slip_sigma > 0 ? std::clamp(slip(odometry_engine_), 0.0, 0.5)
                                  : noise.slip_mean;
    };
    slip_left_ = draw();
    slip_right_ = draw();
    next_slip_change_s_ = t + noise.slip_period_s;
  }
  const double ground_left = motor_left_ * (1.0 - slip_left_);
  const double ground_right = motor_right_ * (1.0 - slip_right_);
  const double v = (ground_left + ground_right) / 2.0;
  const double w = (ground_right - ground_left) / options_.axle_length_m;
  const Eigen::Vector3d x_B = X_WB_now.linear().col(0);
  b.robot->setLinearVelocity(btVector3(v * x_B.x(), v * x_B.y(), 0));
  b.robot->setAngularVelocity(btVector3(0, 0, w));

  b.world.stepSimulation(dt, 0, dt);
  ++steps_;

  // Encoders count the motors' turn, with noise and a scale error.
  double d_left = motor_left_ * dt, d_right = motor_right_ * dt;
  d_left *= 1.0 + scale_left_;
  d_right *= 1.0 + scale_right_;
  if (noise.encoder_sigma_m_per_sqrt_m > 0) {
    std::normal_distribution<double> unit(0.0, 1.0);
    d_left += noise.encoder_sigma_m_per_sqrt_m * std::sqrt(std::abs(motor_left_ * dt)) *
              unit(odometry_engine_);
    d_right += noise.encoder_sigma_m_per_sqrt_m * std::sqrt(std::abs(motor_right_ * dt)) *
               unit(odometry_engine_);
  }
  odo_left_m_ += d_left;
  odo_right_m_ += d_right;
  // Dead reckoning (midpoint rule).
  const double ds = (d_left + d_right) / 2.0;
  const double dyaw = (d_right - d_left) / options_.axle_length_m;
  const double mid = odo_yaw_ + dyaw / 2.0;
  odo_x_ += ds * std::cos(mid);
  odo_y_ += ds * std::sin(mid);
  odo_yaw_ = WrapAngle(odo_yaw_ + dyaw);
  odo_ring_angle_ = RingFollower::RingAngle(PlanarToX(odo_x_, odo_y_, 0, 0), odo_ring_angle_);
}

}  // namespace nbv::sim::internal
