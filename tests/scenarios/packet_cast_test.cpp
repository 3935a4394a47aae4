// Ray packets and in-frame threads give the pixels of the one-ray-at-a-time pass: depth and
// material of every pixel, for the built-in scenes at trajectory poses and at poses chosen for
// hard cases (inside an obstacle, grazing a wall, high above the terrain), and for rays of a
// scene whose primitives tie (coincident surfaces of different materials).

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <bit>
#include <cmath>
#include <random>
#include <vector>

#include "gleanmer/scenarios/builtin_scenarios.h"
#include "gleanmer/scenarios/coherent_ray_caster.h"
#include "gleanmer/scenarios/depth_renderer.h"

namespace gs = gleanmer::scenarios;
using Eigen::Vector3f;

namespace {

// Camera looking along `forward` (z axis of the camera), image y pointing down.
gleanmer::gmmap::Pose lookAlong(const Vector3f& position, const Vector3f& forward) {
  gleanmer::gmmap::Pose pose;
  const Vector3f z = forward.normalized();
  const Vector3f x = z.cross(Vector3f::UnitZ()).normalized();
  pose.rotation.col(0) = x;
  pose.rotation.col(1) = z.cross(x);
  pose.rotation.col(2) = z;
  pose.translation = position;
  return pose;
}

struct TrueDepth {
  std::vector<float> z;
  std::vector<std::uint16_t> material;
};

TrueDepth trueDepth(const gs::DepthRenderer& r, const gleanmer::gmmap::Pose& pose,
                    const gs::RenderExecution& e) {
  TrueDepth out;
  r.renderTrueDepth(pose, out.z, &out.material, e);
  return out;
}

// Packets on one thread, packets on two and three threads, and one ray at a time on two threads
// against one ray at a time on one thread, pixel by pixel (bit patterns, so -0 and 0 differ).
// Packets in eight AVX lanes (where the CPU has AVX) and in two groups of four SSE2 lanes.
void expectSamePixels(const gs::DepthRenderer& r, const gleanmer::gmmap::Pose& pose,
                      const std::string& what) {
  const TrueDepth ref = trueDepth(r, pose, {.threads = 1, .packets = false});
  int returns = 0;
  for (float v : ref.z)
    returns += v > 0.0f;
  for (const gs::RenderExecution e :
       {gs::RenderExecution{.threads = 1, .packets = true},
        gs::RenderExecution{.threads = 2, .packets = true},
        gs::RenderExecution{.threads = 3, .packets = true},
        gs::RenderExecution{.threads = 2, .packets = false},
        gs::RenderExecution{.threads = 1, .packets = true, .lanes = true, .wide_lanes = false},
        gs::RenderExecution{.threads = 2, .packets = true, .lanes = true, .wide_lanes = false},
        gs::RenderExecution{.threads = 1, .packets = true, .lanes = true, .avx512 = false}}) {
    const TrueDepth got = trueDepth(r, pose, e);
    ASSERT_EQ(got.z.size(), ref.z.size());
    int differ = 0;
    for (std::size_t i = 0; i < ref.z.size(); ++i) {
      differ += std::bit_cast<std::uint32_t>(got.z[i]) != std::bit_cast<std::uint32_t>(ref.z[i]) ||
                got.material[i] != ref.material[i];
    }
    EXPECT_EQ(differ, 0) << what << ": threads " << e.threads << ", packets " << e.packets
                         << ", wide lanes " << e.wide_lanes << ", avx512 " << e.avx512 << " ("
                         << returns << " returns)";
  }
}

TEST(PacketCast, BuiltinScenesAtTrajectoryPoses) {
  for (const char* name : {"room", "city", "forest"}) {
    const auto sc = gs::loadScenario(name);
    for (int k : {0, sc->frameCount() / 3, 2 * sc->frameCount() / 3})
      expectSamePixels(sc->renderer(), sc->pose(k),
                       std::string(name) + " frame " + std::to_string(k));
  }
}

// City frames where a packet's walk finds, first, its hint (a lamp post's cylinder) for a ray
// whose own hint is another primitive, while that ray's single cast rejects the cylinder by its
// bounds and sees the ground: the packet must follow the single cast, not its walk.
TEST(PacketCast, CityFramesWhereTheWalksHintIsRejectedByItsBounds) {
  const auto sc = gs::loadScenario("city");
  for (int k : {220, 313})
    expectSamePixels(sc->renderer(), sc->pose(k), "city frame " + std::to_string(k));
}

TEST(PacketCast, BuiltinScenesAtHardPoses) {
  for (const char* name : {"room", "city", "forest"}) {
    const auto sc = gs::loadScenario(name);
    const gs::Scene& scene = *sc->scene();
    const Eigen::AlignedBox3f b = scene.bounds();
    // Inside an obstacle: the first occupied point of a grid over the scene.
    bool inside_found = false;
    for (float fx = 0.1f; fx < 1.0f && !inside_found; fx += 0.05f) {
      for (float fy = 0.1f; fy < 1.0f && !inside_found; fy += 0.05f) {
        const Vector3f p(b.min().x() + fx * b.sizes().x(), b.min().y() + fy * b.sizes().y(),
                         b.min().z() + 0.3f * b.sizes().z());
        if (!scene.occupied(p)) continue;
        inside_found = true;
        expectSamePixels(sc->renderer(), lookAlong(p, Vector3f(1.0f, 0.3f, -0.1f)),
                         std::string(name) + " inside an obstacle");
      }
    }
    EXPECT_TRUE(inside_found) << name;
    // Along the scene's low-x side, turned 3 degrees towards it: most rays graze the surfaces
    // there (a wall in the room).
    const Vector3f start = sc->pose(0).translation;
    const Vector3f near_wall(b.min().x() + 0.4f, start.y(), start.z());
    if (!scene.occupied(near_wall)) {
      const float a = 3.0f * 3.14159265f / 180.0f;
      expectSamePixels(sc->renderer(),
                       lookAlong(near_wall, Vector3f(-std::sin(a), std::cos(a), 0.0f)),
                       std::string(name) + " grazing");
    }
    // High above the ground, looking down at 40 degrees (the forest's terrain).
    const Vector3f high(start.x(), start.y(), b.max().z() + 5.0f);
    expectSamePixels(sc->renderer(), lookAlong(high, Vector3f(1.0f, 0.2f, -0.84f)),
                     std::string(name) + " above");
  }
}

// Rays through a bundle of the room from random camera positions of its trajectory: castPacket
// and castPackets (eight AVX lanes where the CPU has them, the walk compiled for AVX-512 where it
// has that, and two groups of four SSE2 lanes) against castInto once per ray, the hint carried
// along, for distance, hit and primitive.
void expectPacketsEqualSingleCasts(bool wide_lanes, bool avx512) {
  const auto sc = gs::loadScenario("room");
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> jitter(-1.0f, 1.0f);
  int hits = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const gleanmer::gmmap::Pose pose = sc->pose((trial * 97) % sc->frameCount());
    gs::CoherentRayCaster packet_caster(*sc->scene(), pose.translation, wide_lanes, avx512);
    gs::CoherentRayCaster single_caster(*sc->scene(), pose.translation);
    const Vector3f centre = pose.rotation.col(2);
    const Vector3f side = pose.rotation.col(0) * 0.05f;
    const Vector3f down = pose.rotation.col(1) * 0.05f;
    const Vector3f corners[4] = {
        (centre - side - down).normalized(), (centre + side - down).normalized(),
        (centre + side + down).normalized(), (centre - side + down).normalized()};
    packet_caster.setBundle(corners, 20.0f);
    single_caster.setBundle(corners, 20.0f);
    std::uint32_t packet_hint = 0xFFFFFFFFu;
    std::uint32_t single_hint = 0xFFFFFFFFu;
    for (int k = 0; k < 64; k += 2) {
      gs::CoherentRayCaster::Packet pair[2];
      for (int j = 0; j < 2; ++j) {
        for (int i = 0; i < gs::CoherentRayCaster::Packet::kRays; ++i) {
          // Inside the bundle; sometimes nearly equal rays, sometimes scattered ones.
          const float s = (k + j) % 4 == 0 ? 0.0f : 0.9f;
          const float x = 0.9f * jitter(rng) + s * 0.1f * jitter(rng);
          const float y = 0.9f * jitter(rng);
          const Vector3f d = (centre + x * side + y * down).normalized();
          for (int a = 0; a < 3; ++a)
            pair[j].dir[a][i] = d[a];
          pair[j].max_range[i] = 5.0f + 10.0f * (1.0f + jitter(rng));
        }
      }
      // One packet at a time, or both in one call (one shared walk with AVX).
      if (k % 4 == 0) {
        packet_caster.castPackets(pair[0], pair[1], packet_hint);
      } else {
        packet_caster.castPacket(pair[0], packet_hint);
        packet_caster.castPacket(pair[1], packet_hint);
      }
      for (int q = 0; q < 2 * gs::CoherentRayCaster::Packet::kRays; ++q) {
        const int i = q % gs::CoherentRayCaster::Packet::kRays;
        const gs::CoherentRayCaster::Packet& p = pair[q / gs::CoherentRayCaster::Packet::kRays];
        std::uint32_t prim;
        float t = -1.0f;
        const bool hit =
            single_caster.castInto(p.direction(i), p.max_range[i], single_hint, &prim, t);
        ASSERT_EQ(p.hit[i], hit);
        if (hit) {
          ++hits;
          ASSERT_EQ(std::bit_cast<std::uint32_t>(p.t[i]), std::bit_cast<std::uint32_t>(t));
        }
        ASSERT_EQ(p.primitive[i], prim);
      }
      ASSERT_EQ(packet_hint, single_hint);
    }
  }
  EXPECT_GT(hits, 20000);
}

TEST(PacketCast, PacketsEqualSingleCasts) {
  expectPacketsEqualSingleCasts(true, true);
}

TEST(PacketCast, AvxPacketsEqualSingleCasts) {
  expectPacketsEqualSingleCasts(true, false);
}

TEST(PacketCast, FourLanePacketsEqualSingleCasts) {
  expectPacketsEqualSingleCasts(false, false);
}

// Pairs of primitives of two materials sharing a surface (boxes with a common face, cylinders
// on one axis, equal spheres): where a ray hits both at the same distance, the material seen
// depends on the tie rule alone (the primitive tested first wins: the previous ray's, else the
// nearer bounds, else the lower index), so the shared parts show either material depending on
// where the scan came from. Packets must apply the rule as single rays do.
TEST(PacketCast, TiesResolveAsSingleRays) {
  gs::SceneBuilder builder;
  const std::uint16_t red = builder.addMaterial({"red", 0.5f});
  const std::uint16_t blue = builder.addMaterial({"blue", 0.25f});
  auto pair = [&](gs::Primitive p, const Vector3f& offset) {
    p.material = red;
    builder.add(p);
    p.material = blue;
    p.center += offset;
    builder.add(p);
  };
  pair(gs::makeBox(Vector3f(2.0f, -1.0f, -1.0f), Vector3f(3.0f, 1.0f, 1.0f)),
       Vector3f(0.0f, 0.7f, 0.0f));
  pair(gs::makeBox(Vector3f(2.5f, 1.0f, -1.0f), Vector3f(3.5f, 2.0f, 0.5f)),
       Vector3f(0.0f, 0.0f, -0.6f));
  pair(gs::makeSphere(Vector3f(1.5f, -1.5f, 0.5f), 0.4f), Vector3f::Zero());
  pair(gs::makeCylinder(Vector3f(1.8f, 1.2f, -1.0f), Vector3f(1.8f, 1.2f, 1.0f), 0.3f),
       Vector3f(0.0f, 0.0f, 0.5f));
  pair(gs::makeOrientedBox(
           Vector3f(2.0f, 0.0f, 1.4f), Vector3f(0.3f, 0.5f, 0.2f),
           Eigen::AngleAxisf(0.5f, Vector3f(0.3f, 1.0f, 0.2f).normalized()).toRotationMatrix()),
       Vector3f(0.0f, 0.0f, 0.1f));
  const gs::Scene scene = std::move(builder).build();
  gs::SensorModel sensor;
  sensor.intrinsics = {160, 120, 100.0f, 100.0f, 79.5f, 59.5f};
  sensor.max_range_m = 10.0f;
  sensor.min_range_m = 0.1f;
  const gs::DepthRenderer renderer(scene, sensor, 1);
  const auto pose = lookAlong(Vector3f(0.0f, 0.0f, 0.2f), Vector3f(1.0f, 0.05f, 0.0f));
  const TrueDepth ref = trueDepth(renderer, pose, {.threads = 1, .packets = false});
  int seen[3] = {0, 0, 0};
  for (std::uint16_t m : ref.material)
    ++seen[m];
  // Both materials of the pair are seen: the tie rule decides real pixels.
  EXPECT_GT(seen[red], 100);
  EXPECT_GT(seen[blue], 100);
  expectSamePixels(renderer, pose, "coincident primitives");
}

// A height field alone (random heights, a flat patch, a cliff), cast at from poses that stress
// the terrain lanes: steeply down, grazing low over it, along a grid axis and along the cell
// diagonals (a pixel column with a ray component exactly 0, or with equal x and y), up from below
// its bottom, and up from above its top (no hits).
TEST(PacketCast, TerrainAtHardPoses) {
  gs::HeightField field;
  field.origin = Eigen::Vector2f(-10.0f, -10.0f);
  field.cell = 0.5f;
  field.nx = field.ny = 41;
  field.bottom = -1.0f;
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> height(0.0f, 2.0f);
  for (int j = 0; j < field.ny; ++j) {
    for (int i = 0; i < field.nx; ++i) {
      float h = height(rng);
      if (i >= 10 && i < 20 && j >= 10 && j < 20) h = 0.5f;  // flat
      if (i >= 30) h += 3.0f;                                // cliff
      field.heights.push_back(h);
    }
  }
  gs::SceneBuilder builder;
  builder.addTerrain(field);
  const gs::Scene scene = std::move(builder).build();
  gs::SensorModel sensor;
  sensor.intrinsics = {160, 120, 100.0f, 100.0f, 80.0f, 60.0f};  // column 80: x = 0 exactly
  sensor.max_range_m = 40.0f;
  const gs::DepthRenderer renderer(scene, sensor, 1);
  struct View {
    const char* what;
    Vector3f position, forward;
    bool hits;
  };
  for (const View& view : {View{"down", {0.3f, 0.2f, 6.0f}, {0.2f, 0.1f, -1.0f}, true},
                           View{"grazing", {-8.0f, 0.1f, 2.3f}, {1.0f, 0.02f, -0.05f}, true},
                           View{"along x", {-9.0f, 0.0f, 1.5f}, {1.0f, 0.0f, -0.2f}, true},
                           View{"diagonal", {-9.0f, -9.0f, 3.0f}, {1.0f, 1.0f, -0.3f}, true},
                           View{"from below", {0.0f, 0.0f, -2.0f}, {0.3f, 0.1f, 1.0f}, true},
                           View{"above, up", {0.0f, 0.0f, 10.0f}, {0.3f, 0.2f, 1.0f}, false}}) {
    const auto pose = lookAlong(view.position, view.forward);
    const TrueDepth ref = trueDepth(renderer, pose, {.threads = 1, .packets = false});
    int returns = 0;
    for (float v : ref.z)
      returns += v > 0.0f;
    if (view.hits) {
      EXPECT_GT(returns, 2000) << view.what;
    } else {
      EXPECT_EQ(returns, 0) << view.what;
    }
    expectSamePixels(renderer, pose, std::string("terrain ") + view.what);
  }
}

// The sensor image (steps 1-9) on two threads is the one-thread image.
TEST(PacketCast, SensorImageOnTwoThreads) {
  for (const char* name : {"room", "forest"}) {
    const auto sc = gs::loadScenario(name);
    const int k = sc->frameCount() / 2;
    const auto one = sc->renderer().render(sc->pose(k), k, {.threads = 1, .packets = false});
    const auto two = sc->renderer().render(sc->pose(k), k, {.threads = 2, .packets = true});
    EXPECT_EQ(one.units, two.units) << name;
  }
}

}  // namespace
