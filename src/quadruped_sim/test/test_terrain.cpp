// Terrain: grids, CSV import, and the ODE heightfield orientation (ODE is Y-up): one bump at a
// known (x, y) must be found there by a probe in the physics world, and nowhere else.
#include "quadruped_sim/simulator.h"
#include "quadruped_sim/terrain.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

using quadruped_sim::HeightGrid;
using quadruped_sim::RobotModel;
using quadruped_sim::SimConfig;
using quadruped_sim::Simulator;
using quadruped_sim::Terrain;
using quadruped_sim::TerrainConfig;
using namespace quadruped_sim_test;

namespace
{
// 3 m x 2 m (not square, so a swapped axis shows), 2 cm cells, one 5 cm Gaussian bump at (bx, by).
HeightGrid oneBump(double bx, double by)
{
  const int nx = 151, ny = 101;
  const double res = 0.02;
  std::vector<double> h(nx * ny);
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix)
    {
      const double x = -1.5 + ix * res, y = -1.0 + iy * res;
      h[iy * nx + ix] = 0.05 * std::exp(-((x - bx) * (x - bx) + (y - by) * (y - by)) / (2 * 0.08 * 0.08));
    }
  return HeightGrid(nx, ny, res, h);
}
}  // namespace

TEST(Terrain, GridCoordinates)
{
  const HeightGrid g = oneBump(0.6, -0.4);
  EXPECT_DOUBLE_EQ(g.xMin(), -1.5);
  EXPECT_DOUBLE_EQ(g.yMin(), -1.0);
  EXPECT_NEAR(g.height(0.6, -0.4), 0.05, 1e-9);
  EXPECT_NEAR(g.height(0.6, 0.4), 0.0, 1e-6);
  EXPECT_NEAR(g.height(-0.6, -0.4), 0.0, 1e-6);
}

TEST(Terrain, HeightfieldBumpIsWhereTheGridSays)
{
  const RobotModel m = RobotModel::fromUrdf(urdfXml());
  SimConfig c = standingConfig(m);
  c.initial.x = -1.0;  // robot away from the bump
  Simulator sim(m, Terrain(oneBump(0.6, -0.4)), c);
  EXPECT_NEAR(sim.probeTerrainHeight(0.6, -0.4), 0.05, 0.002);
  EXPECT_NEAR(sim.probeTerrainHeight(0.6, 0.4), 0.0, 0.001);    // mirrored in y: flat
  EXPECT_NEAR(sim.probeTerrainHeight(-0.6, -0.4), 0.0, 0.001);  // mirrored in x: flat
  EXPECT_NEAR(sim.probeTerrainHeight(-0.4, 0.6), 0.0, 0.001);   // x and y swapped: flat
  // Flank of the bump, everywhere the same as the grid's own interpolation.
  for (double d : {0.05, 0.1})
    for (double a : {0.0, 1.0, 2.5, 4.0})
    {
      const double x = 0.6 + d * std::cos(a), y = -0.4 + d * std::sin(a);
      EXPECT_NEAR(sim.probeTerrainHeight(x, y), sim.terrain().height(x, y), 0.0015) << x << ", " << y;
    }
}

TEST(Terrain, SlopeAndFlatProbe)
{
  const RobotModel m = RobotModel::fromUrdf(urdfXml());
  TerrainConfig tc;
  tc.type = TerrainConfig::Type::kSlope;
  tc.slope_angle = 0.1;
  Simulator sim(m, Terrain(tc), standingConfig(m));
  EXPECT_NEAR(sim.probeTerrainHeight(1.0, 0.3), std::tan(0.1), 1e-4);
  EXPECT_NEAR(sim.terrain().height(1.0, 0.3), std::tan(0.1), 1e-12);
  tc.slope_angle = 2.0;
  EXPECT_THROW(Terrain bad(tc), std::invalid_argument);
}

TEST(Terrain, RandomBumpsReproducibleAndBounded)
{
  const HeightGrid a = HeightGrid::randomBumps(2.0, 1.0, 0.02, 0.03, 0.25, 5);
  const HeightGrid b = HeightGrid::randomBumps(2.0, 1.0, 0.02, 0.03, 0.25, 5);
  const HeightGrid c = HeightGrid::randomBumps(2.0, 1.0, 0.02, 0.03, 0.25, 6);
  EXPECT_EQ(a.nx(), 101);
  EXPECT_EQ(a.ny(), 51);
  EXPECT_TRUE(a.heights() == b.heights());
  EXPECT_FALSE(a.heights() == c.heights());
  EXPECT_GE(a.minHeight(), 0.0);
  EXPECT_LE(a.maxHeight(), 0.03);
  EXPECT_GT(a.maxHeight() - a.minHeight(), 0.01);
  // Smooth: neighbouring samples differ by far less than the amplitude.
  for (int ix = 1; ix < a.nx(); ++ix)
    EXPECT_LT(std::abs(a.at(ix, 10) - a.at(ix - 1, 10)), 0.03 * 0.2);
  EXPECT_THROW(HeightGrid::randomBumps(2.0, 1.0, 0.0, 0.03, 0.25, 5), std::invalid_argument);
}

TEST(Terrain, CsvRowsAreYColumnsAreX)
{
  const std::string path = testing::TempDir() + "/terrain_test.csv";
  {
    std::ofstream out(path);
    out << "# heights [m]\n0, 0, 0\n0, 0, 0.1\n";
  }
  const HeightGrid g = HeightGrid::fromCsv(path, 0.5);
  EXPECT_EQ(g.nx(), 3);
  EXPECT_EQ(g.ny(), 2);
  EXPECT_DOUBLE_EQ(g.at(2, 1), 0.1);
  EXPECT_NEAR(g.height(0.5, 0.25), 0.1, 1e-12);  // +x, +y corner
  EXPECT_NEAR(g.height(0.5, -0.25), 0.0, 1e-12);
  {
    std::ofstream out(path);
    out << "0, 0\n0, x\n";
  }
  EXPECT_THROW(HeightGrid::fromCsv(path, 0.5), std::invalid_argument);
  {
    std::ofstream out(path);
    out << "0, 0\n0\n";
  }
  EXPECT_THROW(HeightGrid::fromCsv(path, 0.5), std::invalid_argument);
  EXPECT_THROW(HeightGrid::fromCsv(path + ".missing", 0.5), std::invalid_argument);
  std::remove(path.c_str());
  EXPECT_THROW(TerrainConfig::parseType("moon"), std::invalid_argument);
}

TEST(Terrain, StepHeightEitherSideOfTheEdge)
{
  TerrainConfig tc;
  tc.type = TerrainConfig::parseType("step");
  tc.step_x = 0.4;
  for (double h : {0.02, -0.02})
  {
    tc.step_height = h;
    const Terrain t(tc);
    EXPECT_EQ(t.height(0.39, 0.3), 0.0);
    EXPECT_EQ(t.height(-2.0, -1.0), 0.0);
    EXPECT_EQ(t.height(0.4, 0.0), h);  // the edge belongs to the far side
    EXPECT_EQ(t.height(0.41, -0.7), h);
    EXPECT_EQ(t.height(5.0, 2.0), h);
  }
  for (double bad : {0.0, 0.6, -0.6, std::nan(""), HUGE_VAL})
  {
    tc.step_height = bad;
    EXPECT_THROW(Terrain t(tc), std::invalid_argument) << bad;
  }
  tc.step_height = 0.02;
  tc.step_x = std::nan("");
  EXPECT_THROW(Terrain t(tc), std::invalid_argument);
}

// The ODE geometry (plane + box) must have its edge where Terrain::height says, for a step up and a step down.
TEST(Terrain, StepProbeMatchesTheEdge)
{
  const RobotModel m = RobotModel::fromUrdf(urdfXml());
  TerrainConfig tc;
  tc.type = TerrainConfig::Type::kStep;
  tc.step_x = 0.5;
  for (double h : {0.02, -0.03})
  {
    tc.step_height = h;
    Simulator sim(m, Terrain(tc), standingConfig(m));
    for (double x : {-3.0, -0.5, 0.3, 0.49, 0.51, 0.8, 3.0})
      for (double y : {-2.0, 0.0, 1.5})
      {
        EXPECT_NEAR(sim.probeTerrainHeight(x, y), sim.terrain().height(x, y), 1e-9) << h << " at " << x << ", " << y;
        EXPECT_NEAR(sim.terrain().height(x, y), x < 0.5 ? 0.0 : h, 1e-12);
      }
  }
}

// A robot placed beyond the edge of a step down stands on the lower plane (z = h), as on flat ground shifted by h.
TEST(Terrain, StepDownRobotStandsOnTheLowerLevelBeyondTheEdge)
{
  const RobotModel m = RobotModel::fromUrdf(urdfXml());
  TerrainConfig tc;
  tc.type = TerrainConfig::Type::kStep;
  tc.step_x = -2.0;  // whole robot beyond the edge
  tc.step_height = -0.03;
  SimConfig c = standingConfig(m);
  Simulator sim(m, Terrain(tc), c);
  SimConfig flat_c = standingConfig(m);
  Simulator flat(m, Terrain(TerrainConfig{}), flat_c);
  for (int i = 0; i < 500; ++i)
  {
    sim.step();
    flat.step();
  }
  EXPECT_FALSE(sim.fallen());
  EXPECT_NEAR(sim.groundTruth().pose.translation().z(), flat.groundTruth().pose.translation().z() - 0.03, 1e-3);
}
