#include "sim/camera/embree_scene.h"

#include "core/io/check.h"

namespace trisense::sim {

namespace {

void OnEmbreeError(void* /*user*/, RTCError code, const char* message) {
  TS_CHECK(code == RTC_ERROR_NONE) << "Embree error " << static_cast<int>(code) << ": " << message;
}

// Margin of approach slab drawn around the deck, metres.
constexpr float kGroundMarginM = 30.0f;

// Embree's kernels for wider vectors round a hit's distance and barycentrics
// differently, and so shade a few pixels one grey level apart. Pinned to one
// ISA, a seed renders the same images on every x86 machine that has it (an
// AVX-512 node of a cluster and an AVX2 one alike); SSE4.2 is the fallback.
const char* DeviceConfig() {
#if defined(__x86_64__) || defined(__i386__)
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return "isa=avx2";
  return "isa=sse4.2";
#else
  return nullptr;
#endif
}

}  // namespace

EmbreeDevice::EmbreeDevice() : device_(rtcNewDevice(DeviceConfig())) {
  TS_CHECK(device_ != nullptr) << "cannot create Embree device: "
                               << static_cast<int>(rtcGetDeviceError(nullptr));
  rtcSetDeviceErrorFunction(device_, OnEmbreeError, nullptr);
}

EmbreeDevice::~EmbreeDevice() { rtcReleaseDevice(device_); }

void EmbreeScene::AddTriangles(RTCDevice device, const std::vector<Eigen::Vector3f>& vertices,
                               const std::vector<Eigen::Vector3i>& triangles) {
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), vertices.size()));
  for (size_t i = 0; i < vertices.size(); ++i) {
    v[3 * i] = vertices[i].x();
    v[3 * i + 1] = vertices[i].y();
    v[3 * i + 2] = vertices[i].z();
  }
  auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), triangles.size()));
  for (size_t i = 0; i < triangles.size(); ++i) {
    for (int k = 0; k < 3; ++k) idx[3 * i + k] = static_cast<unsigned>(triangles[i][k]);
  }
  rtcCommitGeometry(geom);
  const unsigned id = rtcAttachGeometry(scene_, geom);
  rtcReleaseGeometry(geom);
  if (deck_geom_ == RTC_INVALID_GEOMETRY_ID) {
    deck_geom_ = id;
  } else {
    plate_geoms_.push_back(id);
  }
}

EmbreeScene::EmbreeScene(const EmbreeDevice& device, const World& world)
    : scene_(rtcNewScene(device.get())) {
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
  const DeckConfig& d = world.deck();
  const float x0 = -kGroundMarginM;
  const float x1 = static_cast<float>(d.length_m) + kGroundMarginM;
  const float y0 = static_cast<float>(-0.5 * d.width_m) - kGroundMarginM;
  const float y1 = static_cast<float>(0.5 * d.width_m) + kGroundMarginM;
  if (world.surface().flat()) {
    AddTriangles(device.get(), {{x0, y0, 0}, {x1, y0, 0}, {x1, y1, 0}, {x0, y1, 0}},
                 {{0, 1, 2}, {0, 2, 3}});
  } else {
    std::vector<Eigen::Vector3f> vertices;
    std::vector<Eigen::Vector3i> triangles;
    world.surface().Mesh(x0, x1, y0, y1, &vertices, &triangles);
    AddTriangles(device.get(), vertices, triangles);
  }
  for (const Plate& p : world.plates()) {
    const auto top = p.TopCorners();
    std::vector<Eigen::Vector3f> v;
    for (const auto& c : top) v.push_back(c.cast<float>());
    const double hu = 0.5 * p.length_m, hv = 0.5 * p.width_m;
    for (const Eigen::Vector3d& c :
         {p.ToDeck(-hu, -hv, 0), p.ToDeck(hu, -hv, 0), p.ToDeck(hu, hv, 0), p.ToDeck(-hu, hv, 0)})
      v.push_back(c.cast<float>());
    // Primitives 0-1: top face; 2-9: the four sides (the bottom is never seen).
    std::vector<Eigen::Vector3i> tris = {{0, 1, 2}, {0, 2, 3}};
    for (int i = 0; i < 4; ++i) {
      const int j = (i + 1) % 4;
      tris.push_back({i, 4 + i, 4 + j});
      tris.push_back({i, 4 + j, j});
    }
    AddTriangles(device.get(), v, tris);
  }
  rtcCommitScene(scene_);
  for (size_t i = 0; i < plate_geoms_.size(); ++i) {
    TS_CHECK(plate_geoms_[i] == deck_geom_ + 1 + i) << "Embree geometry ids are not sequential";
  }
}

EmbreeScene::~EmbreeScene() { rtcReleaseScene(scene_); }

}  // namespace trisense::sim
