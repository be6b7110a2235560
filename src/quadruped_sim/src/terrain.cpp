#include "quadruped_sim/terrain.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

namespace quadruped_sim
{
HeightGrid::HeightGrid(int nx, int ny, double resolution, std::vector<double> heights)
  : nx_(nx), ny_(ny), resolution_(resolution), heights_(std::move(heights))
{
  if (nx < 2 || ny < 2)
    throw std::invalid_argument("terrain: a height grid needs at least 2 x 2 samples");
  if (!std::isfinite(resolution) || resolution <= 0.0)
    throw std::invalid_argument("terrain: resolution must be > 0");
  if (heights_.size() != static_cast<std::size_t>(nx) * ny)
    throw std::invalid_argument("terrain: height grid has " + std::to_string(heights_.size()) + " samples, expected " +
                                std::to_string(nx * ny));
  for (double h : heights_)
    if (!std::isfinite(h))
      throw std::invalid_argument("terrain: non-finite height in the grid");
}

HeightGrid HeightGrid::randomBumps(double size_x, double size_y, double resolution, double amplitude, double wavelength,
                                   std::uint32_t seed)
{
  if (!(size_x > 0.0 && size_y > 0.0 && resolution > 0.0 && wavelength > 0.0 && amplitude >= 0.0) ||
      !std::isfinite(size_x + size_y + resolution + wavelength + amplitude))
    throw std::invalid_argument("terrain: bumps need size_x, size_y, resolution, wavelength > 0 and amplitude >= 0");
  const int nx = static_cast<int>(std::lround(size_x / resolution)) + 1;
  const int ny = static_cast<int>(std::lround(size_y / resolution)) + 1;
  const int lx = static_cast<int>(std::ceil(size_x / wavelength)) + 2;
  const int ly = static_cast<int>(std::ceil(size_y / wavelength)) + 2;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, amplitude);
  std::vector<double> lattice(static_cast<std::size_t>(lx) * ly);
  for (double& v : lattice)
    v = u(rng);
  std::vector<double> h(static_cast<std::size_t>(nx) * ny);
  auto smooth = [](double t) {
    return 0.5 - 0.5 * std::cos(M_PI * t);
  };
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix)
    {
      // Lattice coordinates measured from the -x/-y corner of the grid.
      const double gx = ix * resolution / wavelength;
      const double gy = iy * resolution / wavelength;
      const int cx = std::min(static_cast<int>(gx), lx - 2);
      const int cy = std::min(static_cast<int>(gy), ly - 2);
      const double tx = smooth(gx - cx);
      const double ty = smooth(gy - cy);
      auto l = [&](int a, int b) {
        return lattice[static_cast<std::size_t>(b) * lx + a];
      };
      const double bottom = l(cx, cy) * (1 - tx) + l(cx + 1, cy) * tx;
      const double top = l(cx, cy + 1) * (1 - tx) + l(cx + 1, cy + 1) * tx;
      h[static_cast<std::size_t>(iy) * nx + ix] = bottom * (1 - ty) + top * ty;
    }
  return HeightGrid(nx, ny, resolution, std::move(h));
}

HeightGrid HeightGrid::fromCsv(const std::string& path, double resolution)
{
  std::ifstream in(path);
  if (!in)
    throw std::invalid_argument("terrain: cannot open CSV file '" + path + "'");
  std::vector<double> h;
  int nx = -1;
  int ny = 0;
  std::string line;
  while (std::getline(in, line))
  {
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#')
      continue;
    std::stringstream ss(line);
    std::string cell;
    int n = 0;
    while (std::getline(ss, cell, ','))
    {
      try
      {
        std::size_t used = 0;
        h.push_back(std::stod(cell, &used));
        if (cell.find_first_not_of(" \t\r", used) != std::string::npos)
          throw std::invalid_argument(cell);
      }
      catch (const std::exception&)
      {
        throw std::invalid_argument("terrain: '" + path + "' row " + std::to_string(ny + 1) + ": not a number: '" +
                                    cell + "'");
      }
      ++n;
    }
    if (nx >= 0 && n != nx)
      throw std::invalid_argument("terrain: '" + path + "' row " + std::to_string(ny + 1) + " has " +
                                  std::to_string(n) + " values, the first row " + std::to_string(nx));
    nx = n;
    ++ny;
  }
  return HeightGrid(nx, ny, resolution, std::move(h));
}

double HeightGrid::minHeight() const
{
  return *std::min_element(heights_.begin(), heights_.end());
}

double HeightGrid::maxHeight() const
{
  return *std::max_element(heights_.begin(), heights_.end());
}

double HeightGrid::height(double x, double y) const
{
  const double gx = std::clamp((x - xMin()) / resolution_, 0.0, nx_ - 1.0);
  const double gy = std::clamp((y - yMin()) / resolution_, 0.0, ny_ - 1.0);
  const int cx = std::min(static_cast<int>(gx), nx_ - 2);
  const int cy = std::min(static_cast<int>(gy), ny_ - 2);
  const double tx = gx - cx;
  const double ty = gy - cy;
  const double bottom = at(cx, cy) * (1 - tx) + at(cx + 1, cy) * tx;
  const double top = at(cx, cy + 1) * (1 - tx) + at(cx + 1, cy + 1) * tx;
  return bottom * (1 - ty) + top * ty;
}

TerrainConfig::Type TerrainConfig::parseType(const std::string& name)
{
  if (name == "flat")
    return Type::kFlat;
  if (name == "slope")
    return Type::kSlope;
  if (name == "bumps")
    return Type::kBumps;
  if (name == "csv")
    return Type::kCsv;
  if (name == "step")
    return Type::kStep;
  throw std::invalid_argument("terrain/type: '" + name + "' is not one of flat, slope, bumps, csv, step");
}

Terrain::Terrain(const TerrainConfig& c) : type_(c.type), slope_angle_(c.slope_angle)
{
  switch (c.type)
  {
    case TerrainConfig::Type::kFlat:
      break;
    case TerrainConfig::Type::kSlope:
      if (!std::isfinite(c.slope_angle) || std::abs(c.slope_angle) >= M_PI / 3)
        throw std::invalid_argument("terrain/slope_angle must be finite and within +/-60 degrees");
      break;
    case TerrainConfig::Type::kBumps:
      grid_.push_back(HeightGrid::randomBumps(c.size_x, c.size_y, c.resolution, c.amplitude, c.wavelength, c.seed));
      break;
    case TerrainConfig::Type::kCsv:
      grid_.push_back(HeightGrid::fromCsv(c.csv_file, c.resolution));
      break;
    case TerrainConfig::Type::kStep:
      // A zero step would build a box of no thickness; more than 0.5 m is no longer "a step" for this robot.
      if (!std::isfinite(c.step_height) || c.step_height == 0.0 || std::abs(c.step_height) > 0.5)
        throw std::invalid_argument("terrain/step_height must be finite, non-zero and within +/-0.5 m");
      if (!std::isfinite(c.step_x) || std::abs(c.step_x) > 50.0)
        throw std::invalid_argument("terrain/step_x must be finite and within +/-50 m");
      step_height_ = c.step_height;
      step_x_ = c.step_x;
      break;
  }
}

Terrain::Terrain(HeightGrid grid) : type_(TerrainConfig::Type::kCsv)
{
  grid_.push_back(std::move(grid));
}

double Terrain::height(double x, double y) const
{
  (void)y;
  switch (type_)
  {
    case TerrainConfig::Type::kFlat:
      return 0.0;
    case TerrainConfig::Type::kSlope:
      return x * std::tan(slope_angle_);
    case TerrainConfig::Type::kStep:
      return x >= step_x_ ? step_height_ : 0.0;
    default:
      return grid_.front().height(x, y);
  }
}
}  // namespace quadruped_sim
