// ROS-free terrain: flat ground, a slope, a straight step, or a height grid (random bumps or a CSV file). The same
// description builds the ODE geometry (simulator.cpp) and answers height queries (initial placement,
// penetration checks in tests).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace quadruped_sim
{
// Regular grid of heights [m] centred on the world origin: sample (ix, iy) lies at
// x = x_min + ix * resolution, y = y_min + iy * resolution, stored at heights[iy * nx + ix].
class HeightGrid
{
public:
  // Throws std::invalid_argument for fewer than 2 x 2 samples, a non-positive resolution or
  // non-finite heights.
  HeightGrid(int nx, int ny, double resolution, std::vector<double> heights);

  // Smooth random bumps: heights drawn uniformly in [0, amplitude] on a lattice of spacing
  // `wavelength`, cosine-interpolated in between. Same seed, same terrain.
  static HeightGrid randomBumps(double size_x, double size_y, double resolution, double amplitude, double wavelength,
                                std::uint32_t seed);
  // CSV of heights [m]: one row per y sample (first row at y_min, the -y edge), one column per x sample.
  static HeightGrid fromCsv(const std::string& path, double resolution);

  int nx() const
  {
    return nx_;
  }
  int ny() const
  {
    return ny_;
  }
  double resolution() const
  {
    return resolution_;
  }
  double xMin() const
  {
    return -0.5 * (nx_ - 1) * resolution_;
  }
  double yMin() const
  {
    return -0.5 * (ny_ - 1) * resolution_;
  }
  double at(int ix, int iy) const
  {
    return heights_[static_cast<std::size_t>(iy) * nx_ + ix];
  }
  const std::vector<double>& heights() const
  {
    return heights_;
  }
  double minHeight() const;
  double maxHeight() const;
  // Bilinear interpolation (ODE's heightfield triangulates the cells, which differs from this by at
  // most the curvature inside one cell); clamped at the edges.
  double height(double x, double y) const;

private:
  int nx_;
  int ny_;
  double resolution_;
  std::vector<double> heights_;
};

struct TerrainConfig
{
  enum class Type
  {
    kFlat,
    kSlope,
    kBumps,
    kCsv,
    kStep
  };
  Type type = Type::kFlat;
  double slope_angle = 0.0;                        // [rad] ground rises along +x: z = x tan(angle)
  double size_x = 6.0;                             // [m] heightfield extent along x (bumps)
  double size_y = 6.0;                             // [m] heightfield extent along y (bumps)
  double resolution = 0.02;                        // [m] heightfield sample spacing
  double amplitude = 0.02;                         // [m] bump height (bumps)
  double wavelength = 0.3;                         // [m] bump spacing (bumps)
  std::uint32_t seed = 1;                          // bumps
  std::string csv_file;                            // csv
  double step_height = 0.02;                       // [m] step: ground height beyond the edge (< 0: a step down)
  double step_x = 0.5;                             // [m] step: the edge is the line x = step_x
  static Type parseType(const std::string& name);  // flat, slope, bumps, csv, step; throws otherwise
};

class Terrain
{
public:
  explicit Terrain(const TerrainConfig& config);  // throws std::invalid_argument on bad values
  // Build directly from a grid (tests, tools).
  explicit Terrain(HeightGrid grid);

  TerrainConfig::Type type() const
  {
    return type_;
  }
  double slopeAngle() const
  {
    return slope_angle_;
  }
  // Step: height [m] for x >= stepX() (0 before the edge), edge position along x [m].
  double stepHeight() const
  {
    return step_height_;
  }
  double stepX() const
  {
    return step_x_;
  }
  const HeightGrid* grid() const
  {
    return grid_.empty() ? nullptr : &grid_.front();
  }
  double height(double x, double y) const;

private:
  TerrainConfig::Type type_;
  double slope_angle_ = 0.0;
  double step_height_ = 0.0;
  double step_x_ = 0.0;
  std::vector<HeightGrid> grid_;  // zero or one
};
}  // namespace quadruped_sim
