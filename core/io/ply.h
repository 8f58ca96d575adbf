#pragma once
// Reading PLY files (ASCII or binary little-endian): vertex positions and
// colours, edges and faces, the parts of the format trisense writes
// (fused/landmarks.ply, trajectory.ply, gpr_curtain.ply) and MeshLab and
// CloudCompare read. Other elements and properties are skipped.

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/io/status.h"

namespace trisense::core {

struct PlyMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<std::uint8_t, 3>> colours;  // per vertex; empty without red/green/blue
  std::vector<std::array<int, 2>> edges;
  std::vector<std::vector<int>> faces;
};

Expected<PlyMesh> ReadPly(const std::filesystem::path& path);
// Parses PLY bytes; `name` labels errors.
Expected<PlyMesh> ParsePly(const std::string& bytes, const std::string& name);

}  // namespace trisense::core
