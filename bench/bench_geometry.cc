// Geometry (Embree) benchmarks: scene load + BVH build, and closest-hit / occlusion throughput
// through drnsim::geometry::RayScene beside bare Embree loops over the very same ray arrays, so
// that the API's overhead reads as a ratio (docs/performance.md, "Geometry (Embree)").
//
// Scenes: "office" (procedural, always) and "willowgarage" (scenes/willowgarage.yaml through the
// real scene loader, when that file exists; DRNSIM_BENCH_WILLOWGARAGE=file overrides the path).
#include <benchmark/benchmark.h>
#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "bench_timing.h"
#include "drnsim/geometry/ray_scene.h"
#include "drnsim/scene/scene_file.h"

namespace {

using drnsim::geometry::BuildQuality;
using drnsim::geometry::Hit;
using drnsim::geometry::Ray;
using drnsim::geometry::RayScene;
using drnsim::scene::TriangleSoup;
using Eigen::Vector3f;

// The willowgarage scene file; DRNSIM_BENCH_WILLOWGARAGE overrides it (e.g. a scene that loads
// the collision mesh instead of the visual one).
std::string WillowgaragePath() {
  const char* env = std::getenv("DRNSIM_BENCH_WILLOWGARAGE");
  return env && *env ? env : std::string(DRNSIM_SOURCE_DIR) + "/scenes/willowgarage.yaml";
}
constexpr size_t kNumRays = 1 << 14;  // per iteration; 16 k rays ≈ 2 ms at 8 M rays/s

// ---- procedural office: 15 × 12 rooms of 4 m, door gaps, a desk and a cabinet per room, a
// floor and no ceiling (≈ 12 k triangles, like willowgarage's visual mesh) --------------------
TriangleSoup ProceduralOffice() {
  TriangleSoup soup;
  auto wall = soup.InternMaterial("wall");
  auto floor = soup.InternMaterial("floor");
  auto desk = soup.InternMaterial("desk");
  const int nx = 15, ny = 12;
  const float room = 4.0f, t = 0.1f, h = 2.8f, door = 1.0f;
  soup.AddBox({0, 0, -0.1f}, {nx * room, ny * room, 0}, floor);
  // Walls along x (at y = j·room) and along y (at x = i·room), each room side split by a door.
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i < nx; ++i) {
      float x0 = i * room, x1 = x0 + room, y = j * room, mid = 0.5f * (x0 + x1);
      bool door_here = j > 0 && j < ny;
      soup.AddBox({x0, y - t, 0}, {door_here ? mid - 0.5f * door : x1, y + t, h}, wall);
      if (door_here) soup.AddBox({mid + 0.5f * door, y - t, 0}, {x1, y + t, h}, wall);
    }
  for (int i = 0; i <= nx; ++i)
    for (int j = 0; j < ny; ++j) {
      float y0 = j * room, y1 = y0 + room, x = i * room, mid = 0.5f * (y0 + y1);
      bool door_here = i > 0 && i < nx && (i + j) % 2 == 0;
      soup.AddBox({x - t, y0, 0}, {x + t, door_here ? mid - 0.5f * door : y1, h}, wall);
      if (door_here) soup.AddBox({x - t, mid + 0.5f * door, 0}, {x + t, y1, h}, wall);
    }
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.5f, 2.5f);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      Vector3f a(i * room + u(rng), j * room + u(rng), 0.0f);
      soup.AddBox(a, a + Vector3f(1.2f, 0.6f, 0.75f), desk);
      Vector3f b(i * room + 0.2f, j * room + 3.3f, 0.0f);
      soup.AddBox(b, b + Vector3f(0.8f, 0.5f, 1.8f), desk);
    }
  return soup;
}

// Random rays inside the building's bounds: uniform origins, isotropic unit directions.
std::vector<Ray> RandomRaysInside(const drnsim::scene::Aabb& box, size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Ray> rays(n);
  for (auto& r : rays) {
    Eigen::Vector3d o =
        box.min + (box.max - box.min).cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng)));
    Eigen::Vector3d d(g(rng), g(rng), g(rng));
    r.origin = o.cast<float>();
    r.direction = d.normalized().cast<float>();
  }
  return rays;
}

// ---- bare Embree: the same soup, build quality and ray arrays, no drnsim code in the loop ---
struct BareEmbree {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  explicit BareEmbree(const TriangleSoup& soup) {
    device = rtcNewDevice(nullptr);
    scene = rtcNewScene(device);
    rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_MEDIUM);
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    void* v = rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                      3 * sizeof(float), soup.num_vertices());
    void* i = rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                      3 * sizeof(uint32_t), soup.num_triangles());
    std::memcpy(v, soup.vertices.data(), soup.num_vertices() * 3 * sizeof(float));
    std::memcpy(i, soup.triangles.data(), soup.num_triangles() * 3 * sizeof(uint32_t));
    rtcCommitGeometry(g);
    rtcAttachGeometry(scene, g);
    rtcReleaseGeometry(g);
    rtcCommitScene(scene);
  }
  ~BareEmbree() {
    rtcReleaseScene(scene);
    rtcReleaseDevice(device);
  }
  BareEmbree(const BareEmbree&) = delete;
  BareEmbree& operator=(const BareEmbree&) = delete;

  // rtcIntersect1 per ray; writes the hit distance (∞ on a miss).
  void Intersect1(const std::vector<Ray>& rays, std::vector<float>& t) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    for (size_t k = 0; k < rays.size(); ++k) {
      const Ray& r = rays[k];
      RTCRayHit rh;
      rh.ray.org_x = r.origin.x();
      rh.ray.org_y = r.origin.y();
      rh.ray.org_z = r.origin.z();
      rh.ray.tnear = r.t_near_m;
      rh.ray.dir_x = r.direction.x();
      rh.ray.dir_y = r.direction.y();
      rh.ray.dir_z = r.direction.z();
      rh.ray.time = 0;
      rh.ray.tfar = r.t_far_m;
      rh.ray.mask = 0xFFFFFFFFu;
      rh.ray.id = 0;
      rh.ray.flags = 0;
      rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
      rtcIntersect1(scene, &ctx, &rh);
      t[k] = rh.hit.geomID == RTC_INVALID_GEOMETRY_ID ? INFINITY : rh.ray.tfar;
    }
  }

  // Fills one RTCRay16 from up to 16 rays; lanes past `count` are masked off.
  static void Fill16(const Ray* r, int count, RTCRay16& p, int* valid) {
    for (int i = 0; i < 16; ++i) {
      const Ray& s = r[std::min(i, count - 1)];
      p.org_x[i] = s.origin.x();
      p.org_y[i] = s.origin.y();
      p.org_z[i] = s.origin.z();
      p.tnear[i] = s.t_near_m;
      p.dir_x[i] = s.direction.x();
      p.dir_y[i] = s.direction.y();
      p.dir_z[i] = s.direction.z();
      p.time[i] = 0;
      p.tfar[i] = s.t_far_m;
      p.mask[i] = 0xFFFFFFFFu;
      p.id[i] = static_cast<unsigned>(i);
      p.flags[i] = 0;
      valid[i] = i < count ? -1 : 0;
    }
  }

  // rtcIntersect16 over packets filled from the same Ray array.
  void Intersect16(const std::vector<Ray>& rays, std::vector<float>& t) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    alignas(64) RTCRayHit16 p;
    alignas(64) int valid[16];
    for (size_t base = 0; base < rays.size(); base += 16) {
      int count = static_cast<int>(std::min<size_t>(16, rays.size() - base));
      Fill16(&rays[base], count, p.ray, valid);
      for (int i = 0; i < 16; ++i) {
        p.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
        p.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
      }
      rtcIntersect16(valid, scene, &ctx, &p);
      for (int i = 0; i < count; ++i)
        t[base + i] = p.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID ? INFINITY : p.ray.tfar[i];
    }
  }

  // rtcOccluded16 over packets filled from the same Ray array.
  void Occluded16(const std::vector<Ray>& rays, std::vector<uint8_t>& occ) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    alignas(64) RTCRay16 p;
    alignas(64) int valid[16];
    for (size_t base = 0; base < rays.size(); base += 16) {
      int count = static_cast<int>(std::min<size_t>(16, rays.size() - base));
      Fill16(&rays[base], count, p, valid);
      rtcOccluded16(valid, scene, &ctx, &p);
      for (int i = 0; i < count; ++i) occ[base + i] = p.tfar[i] == -INFINITY;
    }
  }
};

// One benchmarked scene: the soup, the project's RayScene, a bare Embree scene, the rays.
struct Fixture {
  std::string name;
  TriangleSoup soup;
  std::unique_ptr<RayScene> api;
  std::unique_ptr<BareEmbree> bare;
  std::vector<Ray> rays;
  std::vector<Ray> segments;  // the same rays cut to 3 m, for occlusion

  Fixture(std::string n, TriangleSoup s) : name(std::move(n)), soup(std::move(s)) {
    api = std::make_unique<RayScene>(soup);
    bare = std::make_unique<BareEmbree>(soup);
    rays = RandomRaysInside(api->bounds(), kNumRays, 42);
    segments = rays;
    for (auto& r : segments) r.t_far_m = 3.0f;
  }
};

void SetRays(benchmark::State& state, size_t per_iteration) {
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * per_iteration));
}

// ---- (b) closest hit -----------------------------------------------------------------------
void ApiSingle(benchmark::State& state, const Fixture* f) {
  std::vector<Hit> hits(f->rays.size());
  for (auto _ : state) {
    for (size_t k = 0; k < f->rays.size(); ++k) hits[k] = f->api->ClosestHit(f->rays[k]);
    benchmark::DoNotOptimize(hits.data());
    benchmark::ClobberMemory();
  }
  SetRays(state, f->rays.size());
}

void BareSingle(benchmark::State& state, const Fixture* f) {
  std::vector<float> t(f->rays.size());
  for (auto _ : state) {
    f->bare->Intersect1(f->rays, t);
    benchmark::DoNotOptimize(t.data());
    benchmark::ClobberMemory();
  }
  SetRays(state, f->rays.size());
}

void ApiBatch(benchmark::State& state, const Fixture* f) {
  std::vector<Hit> hits(f->rays.size());
  for (auto _ : state) {
    f->api->ClosestHits(f->rays, hits);
    benchmark::DoNotOptimize(hits.data());
    benchmark::ClobberMemory();
  }
  SetRays(state, f->rays.size());
}

void BareBatch(benchmark::State& state, const Fixture* f) {
  std::vector<float> t(f->rays.size());
  for (auto _ : state) {
    f->bare->Intersect16(f->rays, t);
    benchmark::DoNotOptimize(t.data());
    benchmark::ClobberMemory();
  }
  SetRays(state, f->rays.size());
}

// This thread's CPU time (s): the host is shared and preempts us, and wall time then charges
// other processes' work to whichever loop was running.
// API and bare loops alternated inside one benchmark, timed separately in CPU time: the host's
// speed drifts by tens of percent between runs, and interleaving cancels the drift out of the
// ratio. Reports both throughputs and api_over_bare (≥ 0.9 is the acceptance, batched path).
enum class Query { kSingle, kBatch16, kOccluded16 };

template <Query kQuery>
void PairedApiVsBare(benchmark::State& state, const Fixture* f) {
  std::vector<Hit> hits(f->rays.size());
  std::vector<float> t(f->rays.size());
  std::vector<uint8_t> occ(f->rays.size());
  auto run_api = [&] {
    if constexpr (kQuery == Query::kSingle) {
      for (size_t k = 0; k < f->rays.size(); ++k) hits[k] = f->api->ClosestHit(f->rays[k]);
    } else if constexpr (kQuery == Query::kBatch16) {
      f->api->ClosestHits(f->rays, hits);
    } else {
      f->api->Occlusions(f->segments, occ);
    }
    benchmark::DoNotOptimize(hits.data());
    benchmark::DoNotOptimize(occ.data());
    benchmark::ClobberMemory();
  };
  auto run_bare = [&] {
    if constexpr (kQuery == Query::kSingle) {
      f->bare->Intersect1(f->rays, t);
    } else if constexpr (kQuery == Query::kBatch16) {
      f->bare->Intersect16(f->rays, t);
    } else {
      f->bare->Occluded16(f->segments, occ);
    }
    benchmark::DoNotOptimize(t.data());
    benchmark::DoNotOptimize(occ.data());
    benchmark::ClobberMemory();
  };
  const auto [api_s, bare_s] = drnsim::bench::RunPaired(state, run_api, run_bare);
  const double rays = static_cast<double>(state.iterations()) * static_cast<double>(f->rays.size());
  state.counters["api_rays_per_s"] = rays / api_s;
  state.counters["bare_rays_per_s"] = rays / bare_s;
  state.counters["api_over_bare"] = bare_s / api_s;
}

// ---- occlusion (3 m segments) ----------------------------------------------------------------
void ApiOcclusion(benchmark::State& state, const Fixture* f) {
  std::vector<uint8_t> occ(f->segments.size());
  for (auto _ : state) {
    f->api->Occlusions(f->segments, occ);
    benchmark::DoNotOptimize(occ.data());
    benchmark::ClobberMemory();
  }
  SetRays(state, f->segments.size());
}

void BareOcclusion(benchmark::State& state, const Fixture* f) {
  std::vector<uint8_t> occ(f->segments.size());
  for (auto _ : state) {
    f->bare->Occluded16(f->segments, occ);
    benchmark::DoNotOptimize(occ.data());
    benchmark::ClobberMemory();
  }
  SetRays(state, f->segments.size());
}

// ---- (a) load + build ----------------------------------------------------------------------
void LoadAndBuild(benchmark::State& state, const std::string& path) {
  for (auto _ : state) {
    auto scene = drnsim::scene::LoadScene(path);
    RayScene rs(scene.soup);
    benchmark::DoNotOptimize(rs.num_triangles());
  }
}

void LoadOnly(benchmark::State& state, const std::string& path) {
  for (auto _ : state) {
    auto scene = drnsim::scene::LoadScene(path);
    benchmark::DoNotOptimize(scene.soup.num_triangles());
  }
}

void BuildOnly(benchmark::State& state, const Fixture* f) {
  const auto q = static_cast<BuildQuality>(state.range(0));
  for (auto _ : state) {
    RayScene rs(f->soup, q);
    benchmark::DoNotOptimize(rs.num_triangles());
  }
  state.counters["triangles"] = static_cast<double>(f->soup.num_triangles());
}

void RegisterFor(const Fixture* f) {
  const std::string s = "/" + f->name;
  using benchmark::RegisterBenchmark;
  RegisterBenchmark(("build" + s).c_str(), BuildOnly, f)
      ->ArgName("quality")
      ->DenseRange(0, 2)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  for (auto [name, fn] :
       {std::pair{"closest/single_api", &ApiSingle}, std::pair{"closest/single_bare", &BareSingle},
        std::pair{"closest/batch16_api", &ApiBatch}, std::pair{"closest/batch16_bare", &BareBatch},
        std::pair{"occluded/batch16_api", &ApiOcclusion},
        std::pair{"occluded/batch16_bare", &BareOcclusion}})
    RegisterBenchmark((name + s).c_str(), fn, f)
        ->Unit(benchmark::kMicrosecond)
        ->Threads(1)
        ->Threads(2);
  RegisterBenchmark(("closest/paired_single_api_vs_bare" + s).c_str(),
                    PairedApiVsBare<Query::kSingle>, f)
      ->Unit(benchmark::kMicrosecond);
  RegisterBenchmark(("closest/paired_batch16_api_vs_bare" + s).c_str(),
                    PairedApiVsBare<Query::kBatch16>, f)
      ->Unit(benchmark::kMicrosecond);
  RegisterBenchmark(("occluded/paired_batch16_api_vs_bare" + s).c_str(),
                    PairedApiVsBare<Query::kOccluded16>, f)
      ->Unit(benchmark::kMicrosecond);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;

  std::vector<std::unique_ptr<Fixture>> fixtures;
  fixtures.push_back(std::make_unique<Fixture>("office", ProceduralOffice()));
  const std::string willowgarage = WillowgaragePath();
  if (std::filesystem::exists(willowgarage)) {
    benchmark::RegisterBenchmark("load_and_build/willowgarage", LoadAndBuild, willowgarage)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    benchmark::RegisterBenchmark("load/willowgarage", LoadOnly, willowgarage)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    fixtures.push_back(
        std::make_unique<Fixture>("willowgarage", drnsim::scene::LoadScene(willowgarage).soup));
  } else {
    std::fprintf(stderr, "note: %s not found; benchmarking the procedural office only\n",
                 willowgarage.c_str());
  }
  for (const auto& f : fixtures) {
    std::fprintf(stderr, "scene %s: %zu triangles\n", f->name.c_str(), f->soup.num_triangles());
    RegisterFor(f.get());
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
