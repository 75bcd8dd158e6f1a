// CollisionWorld::UavContacts: UAV–UAV and UAV–building penetration, with analytic depths.
#include <gtest/gtest.h>

#include <cmath>

#include "drnsim/physics/collision_world.h"

namespace drnsim::physics {
namespace {

using Eigen::Vector3d;

scene::TriangleSoup Wall() {  // a 0.5 m thick wall, x ∈ [2, 2.5], 3 m tall
  scene::TriangleSoup s;
  s.AddBox({2, -5, 0}, {2.5f, 5, 3}, s.InternMaterial("wall"));
  return s;
}

TEST(UavContacts, TwoOverlappingSpheres) {
  CollisionWorld world(Wall());
  EXPECT_EQ(world.AddUav({0, 0, 1.5}, 0.2), 0);
  EXPECT_EQ(world.AddUav({0.4, 0, 1.5}, 0.3), 1);
  EXPECT_EQ(world.num_uavs(), 2);
  auto contacts = world.UavContacts();
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_EQ(contacts[0].uav_a, 0);
  EXPECT_EQ(contacts[0].uav_b, 1);
  EXPECT_NEAR(contacts[0].depth_m, 0.2 + 0.3 - 0.4, 1e-5);
  // Midway between the surfaces: sphere 0 reaches x = 0.2, sphere 1 starts at x = 0.1.
  EXPECT_NEAR((contacts[0].point_m - Vector3d(0.15, 0, 1.5)).norm(), 0, 1e-5);
}

TEST(UavContacts, SeparatedSpheresGiveNone) {
  CollisionWorld world(Wall());
  world.AddUav({0, 0, 1.5}, 0.2);
  world.AddUav({0.41, 0, 1.5}, 0.2);  // 1 cm apart
  EXPECT_TRUE(world.UavContacts().empty());
  // 2 mm apart, inside Bullet's contact-breaking threshold (0.02 · r = 4 mm): still nothing.
  world.SetUavPosition(1, {0.402, 0, 1.5});
  EXPECT_TRUE(world.UavContacts().empty());
}

TEST(UavContacts, FollowsMovesWithoutStaleContacts) {
  CollisionWorld world(Wall());
  world.AddUav({-3, 0, 1.5}, 0.2);
  world.AddUav({0, 0, 1.5}, 0.2);
  world.AddUav({0, 1, 1.5}, 0.2);
  EXPECT_TRUE(world.UavContacts().empty());
  world.SetUavPosition(2, {0, 0.3, 1.5});  // 0.1 m overlap with UAV 1
  EXPECT_EQ(world.UavPosition(2), Vector3d(0, 0.3, 1.5));
  auto contacts = world.UavContacts();
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_EQ(contacts[0].uav_a, 1);
  EXPECT_EQ(contacts[0].uav_b, 2);
  EXPECT_NEAR(contacts[0].depth_m, 0.1, 1e-5);
  world.SetUavPosition(2, {0, 0.39, 1.5});  // less overlap: the depth follows
  contacts = world.UavContacts();
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_NEAR(contacts[0].depth_m, 0.01, 1e-5);
  world.SetUavPosition(2, {0, 0.405, 1.5});  // 5 mm apart: gone (inside Bullet's
  EXPECT_TRUE(world.UavContacts().empty());  // contact-breaking threshold, yet not reported)
}

TEST(UavContacts, SphereInAWallIsABuildingContact) {
  CollisionWorld world(Wall());
  world.AddUav({1.9, 0, 1.5}, 0.2);  // face x = 2 is 0.1 m away: 0.1 m deep
  world.AddUav({1.0, 0, 1.5}, 0.2);  // free
  auto contacts = world.UavContacts();
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_EQ(contacts[0].uav_a, 0);
  EXPECT_EQ(contacts[0].uav_b, -1);
  EXPECT_NEAR(contacts[0].depth_m, 0.1, 1e-5);
  EXPECT_NEAR(contacts[0].point_m.x(), 2.05, 1e-5);  // midway between x = 2.1 and x = 2
  EXPECT_NEAR(contacts[0].point_m.y(), 0, 1e-5);
  // Slide 1.5 cm along the wall and go deeper: the contact is where the sphere is now, not a
  // point Bullet's contact cache kept from before (it keeps them within 2 cm of drift).
  for (double y : {0.015, 0.03}) {
    world.SetUavPosition(0, {1.85, y, 1.5});
    contacts = world.UavContacts();
    ASSERT_EQ(contacts.size(), 1u);
    EXPECT_NEAR(contacts[0].depth_m, 0.05, 1e-5);
    EXPECT_NEAR(contacts[0].point_m.y(), y, 1e-5);
    EXPECT_NEAR(contacts[0].point_m.x(), 2.025, 1e-5);
  }
  // Just clear of the wall: nothing.
  world.SetUavPosition(0, {1.795, 0, 1.5});
  EXPECT_TRUE(world.UavContacts().empty());
}

TEST(UavContacts, SortedByPairWithBuildingFirst) {
  CollisionWorld world(Wall());
  world.AddUav({1.9, 0, 1.5}, 0.2);   // 0: in the wall and overlapping 1
  world.AddUav({1.6, 0, 1.5}, 0.2);   // 1: overlaps 0
  world.AddUav({0, 2, 1.5}, 0.2);     // 2: overlaps 3
  world.AddUav({0, 2.3, 1.5}, 0.2);   // 3
  world.AddUav({2.1, 3, 1.5}, 0.25);  // 4: in the wall
  auto contacts = world.UavContacts();
  ASSERT_EQ(contacts.size(), 4u);
  const std::pair<int, int> expected[] = {{0, -1}, {0, 1}, {2, 3}, {4, -1}};
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(contacts[i].uav_a, expected[i].first) << i;
    EXPECT_EQ(contacts[i].uav_b, expected[i].second) << i;
    EXPECT_GT(contacts[i].depth_m, 0) << i;
  }
  EXPECT_NEAR(contacts[1].depth_m, 0.1, 1e-5);
  EXPECT_NEAR(contacts[2].depth_m, 0.1, 1e-5);
  // Centre 0.1 m inside the 0.5 m wall, r = 0.25: the building is a surface, so the depth is
  // measured to the nearest face (x = 2): 0.25 − 0.1, not the 0.35 a solid would give.
  EXPECT_NEAR(contacts[3].depth_m, 0.15, 1e-5);
  // Deterministic: the same answer again.
  auto again = world.UavContacts();
  ASSERT_EQ(again.size(), contacts.size());
  for (size_t i = 0; i < again.size(); ++i) {
    EXPECT_EQ(again[i].uav_a, contacts[i].uav_a);
    EXPECT_EQ(again[i].uav_b, contacts[i].uav_b);
    EXPECT_EQ(again[i].depth_m, contacts[i].depth_m);
  }
}

TEST(UavContacts, BadIndicesAreInternalErrors) {
  CollisionWorld world(Wall());
  world.AddUav({0, 0, 1.5}, 0.2);
  EXPECT_THROW(world.SetUavPosition(1, {0, 0, 0}), std::logic_error);
  EXPECT_THROW(world.SetUavPosition(-1, {0, 0, 0}), std::logic_error);
  EXPECT_THROW(world.AddUav({0, 0, 0}, -0.1), std::logic_error);
}

}  // namespace
}  // namespace drnsim::physics
