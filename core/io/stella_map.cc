#include "core/io/stella_map.h"

#include <sqlite3.h>

#include <algorithm>
#include <bit>
#include <cstring>
#include <map>
#include <memory>

#include <Eigen/Geometry>

namespace trisense::core {

namespace {

static_assert(std::endian::native == std::endian::little,
              "stella_vslam's blobs are read as the machine stores numbers");

using Db = std::unique_ptr<sqlite3, decltype(&sqlite3_close)>;
using Statement = std::unique_ptr<sqlite3_stmt, decltype(&sqlite3_finalize)>;

template <typename T>
std::vector<T> Blob(sqlite3_stmt* st, int column) {
  const int bytes = sqlite3_column_bytes(st, column);
  std::vector<T> out(static_cast<size_t>(bytes) / sizeof(T));
  if (!out.empty())
    std::memcpy(out.data(), sqlite3_column_blob(st, column), out.size() * sizeof(T));
  return out;
}

}  // namespace

Expected<StellaMap> ReadStellaMap(const std::filesystem::path& path) {
  const std::string name = path.string();
  if (!std::filesystem::exists(path)) return Status::Error(name + ": no such file");
  sqlite3* raw = nullptr;
  const int opened = sqlite3_open_v2(name.c_str(), &raw, SQLITE_OPEN_READONLY, nullptr);
  Db db(raw, &sqlite3_close);
  if (opened != SQLITE_OK)
    return Status::Error(name + ": cannot open as SQLite (" + sqlite3_errstr(opened) + ")");
  const auto query = [&](const char* sql, Statement* st) -> Status {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db.get(), sql, -1, &s, nullptr) != SQLITE_OK)
      return Status::Error(name + ": not a stella_vslam map database (" + sqlite3_errmsg(db.get()) +
                           ")");
    st->reset(s);
    return Status::Ok();
  };
  StellaMap map;
  Statement st(nullptr, &sqlite3_finalize);
  TS_RETURN_IF_ERROR(query("SELECT id, pos_w FROM landmarks ORDER BY id", &st));
  while (sqlite3_step(st.get()) == SQLITE_ROW) {
    const std::vector<double> p = Blob<double>(st.get(), 1);
    const long long id = sqlite3_column_int64(st.get(), 0);
    if (p.size() != 3 || !Eigen::Vector3d(p[0], p[1], p[2]).allFinite())
      return Status::Error(name + ": landmark " + std::to_string(id) +
                           ": pos_w is not 3 finite float64");
    map.landmarks.push_back({id, Eigen::Vector3d(p[0], p[1], p[2])});
  }
  std::map<long long, std::vector<long long>> associations;
  TS_RETURN_IF_ERROR(query("SELECT id, lm_ids FROM associations", &st));
  while (sqlite3_step(st.get()) == SQLITE_ROW) {
    const std::vector<std::int32_t> ids = Blob<std::int32_t>(st.get(), 1);
    associations[sqlite3_column_int64(st.get(), 0)] = {ids.begin(), ids.end()};
  }
  TS_RETURN_IF_ERROR(
      query("SELECT id, ts, pose_cw, n_keypts, undist_keypts FROM keyframes ORDER BY id", &st));
  while (sqlite3_step(st.get()) == SQLITE_ROW) {
    StellaKeyframe k;
    k.id = sqlite3_column_int64(st.get(), 0);
    k.t_s = sqlite3_column_double(st.get(), 1);
    const std::string where = name + ": keyframe " + std::to_string(k.id);
    const std::vector<double> pose = Blob<double>(st.get(), 2);
    if (pose.size() != 16) return Status::Error(where + ": pose_cw is not 16 float64");
    const Eigen::Map<const Eigen::Matrix4d> m(pose.data());  // column-major, as stella writes it
    if (!m.allFinite()) return Status::Error(where + ": pose_cw is not finite");
    const Eigen::Matrix3d r = m.block<3, 3>(0, 0);
    if ((r.transpose() * r - Eigen::Matrix3d::Identity()).norm() > 1e-6)
      return Status::Error(where + ": pose_cw is not a rigid transform");
    k.cam_from_world = Rigid3d(Eigen::Quaterniond(r).normalized(), m.block<3, 1>(0, 3));
    const long long n = sqlite3_column_int64(st.get(), 3);
    const int bytes = sqlite3_column_bytes(st.get(), 4);
    if (n < 0 || bytes != n * 28)
      return Status::Error(where + ": undist_keypts holds " + std::to_string(bytes) +
                           " bytes for " + std::to_string(n) + " keypoints of 28");
    const auto* blob = static_cast<const unsigned char*>(sqlite3_column_blob(st.get(), 4));
    for (long long i = 0; i < n; ++i) {
      float xy[2];
      std::memcpy(xy, blob + 28 * i, sizeof(xy));
      k.keypoints_px.emplace_back(xy[0], xy[1]);
    }
    const auto a = associations.find(k.id);
    if (a == associations.end() || static_cast<long long>(a->second.size()) != n)
      return Status::Error(where + ": its associations do not hold one landmark id per keypoint");
    k.landmark = a->second;
    map.keyframes.push_back(std::move(k));
  }
  if (map.keyframes.empty()) return Status::Error(name + ": no keyframes");
  return map;
}

}  // namespace trisense::core
