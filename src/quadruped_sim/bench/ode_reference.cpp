// Benchmark (not a test): what ODE itself costs for a world of this size, without any of this
// package's code: a 1.5 kg trunk and 4 legs of 3 links (13 bodies), 12 hinges, a sphere foot per
// leg on a plane, 1.1 ms quickstep with the sim.yaml solver and contact settings. The legs stand
// straight on the plane. Each hinge can get a motor row, stops and feedback as the simulator uses.
// Prints the median and p99 of one collide + quickstep; compare with sim_benchmark's "bare ODE".
// Usage: ode_reference [iterations=50] [motors=1] [stops=1] [feedback=1] [steps=20000]
#include <ode/ode.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace
{
dWorldID world;
dJointGroupID contacts;
int contact_count = 0;

void nearCallback(void*, dGeomID a, dGeomID b)
{
  dContactGeom cg[4];
  const int n = dCollide(a, b, 4, cg, sizeof(dContactGeom));
  for (int i = 0; i < n; ++i)
  {
    dContact c;
    c.surface.mode = dContactApprox1 | dContactSoftCFM | dContactSoftERP;
    c.surface.mu = 1.0;
    c.surface.soft_cfm = 1e-5;
    c.surface.soft_erp = 0.2;
    c.geom = cg[i];
    dJointAttach(dJointCreateContact(world, contacts, &c), dGeomGetBody(a), dGeomGetBody(b));
  }
  contact_count += n;
}
}  // namespace

int main(int argc, char** argv)
{
  const int iterations = argc > 1 ? std::atoi(argv[1]) : 50;
  const bool motors = argc > 2 ? std::atoi(argv[2]) != 0 : true;
  const bool stops = argc > 3 ? std::atoi(argv[3]) != 0 : true;
  const bool feedback = argc > 4 ? std::atoi(argv[4]) != 0 : true;
  const int steps = argc > 5 ? std::atoi(argv[5]) : 20000;
  if (iterations < 1 || steps < 1)
  {
    std::fprintf(stderr, "usage: ode_reference [iterations] [motors] [stops] [feedback] [steps]\n");
    return 2;
  }
  dInitODE2(0);
  dAllocateODEDataForThread(dAllocateMaskAll);
  world = dWorldCreate();
  dWorldSetGravity(world, 0, 0, -9.80665);
  dWorldSetQuickStepNumIterations(world, iterations);
  dWorldSetQuickStepW(world, 1.3);
  dWorldSetERP(world, 0.2);
  dWorldSetCFM(world, 1e-9);
  dWorldSetContactMaxCorrectingVel(world, 1.0);
  dWorldSetContactSurfaceLayer(world, 0.001);
  dSpaceID space = dSimpleSpaceCreate(nullptr);
  contacts = dJointGroupCreate(0);
  dCreatePlane(space, 0, 0, 1, 0);
  const double link = 0.045, foot = 0.01, hip_z = 3 * link + foot;
  dMass m;
  dBodyID trunk = dBodyCreate(world);
  dMassSetBoxTotal(&m, 1.5, 0.25, 0.12, 0.1);
  dBodySetMass(trunk, &m);
  dBodySetPosition(trunk, 0, 0, hip_z);
  std::vector<dJointFeedback> fb(12);
  std::vector<dJointID> hinges;
  int k = 0;
  for (int leg = 0; leg < 4; ++leg)
  {
    const double x = (leg & 1) ? 0.1 : -0.1, y = (leg & 2) ? 0.06 : -0.06;
    dBodyID parent = trunk;
    for (int s = 0; s < 3; ++s, ++k)
    {
      const double top = hip_z - s * link;
      dBodyID b = dBodyCreate(world);
      dMassSetCapsuleTotal(&m, 0.13, 3, 0.01, link - 0.02);
      dBodySetMass(b, &m);
      dBodySetPosition(b, x, y, top - 0.5 * link);
      dJointID h = dJointCreateHinge(world, nullptr);
      dJointAttach(h, b, parent);
      dJointSetHingeAnchor(h, x, y, top);
      dJointSetHingeAxis(h, s == 0 ? 1 : 0, s == 0 ? 0 : 1, 0);
      if (stops)
      {
        dJointSetHingeParam(h, dParamLoStop, -2.0);
        dJointSetHingeParam(h, dParamHiStop, 2.0);
      }
      if (motors)
      {
        // Servo: velocity target (set each step), stall torque, back-EMF CFM 1/0.37.
        dJointSetHingeParam(h, dParamVel, 0.0);
        dJointSetHingeParam(h, dParamFMax, 3.0);
        dJointSetHingeParam(h, dParamCFM, 1.0 / 0.37);
      }
      if (feedback)
        dJointSetFeedback(h, &fb[k]);
      hinges.push_back(h);
      if (s == 2)
      {
        dGeomID g = dCreateSphere(space, foot);
        dGeomSetBody(g, b);
        dGeomSetOffsetPosition(g, 0, 0, -0.5 * link);
      }
      parent = b;
    }
  }
  const auto substep = [&] {
    if (motors)  // position-P servo holding the straight stance, as the simulator's servo law
      for (dJointID h : hinges)
        dJointSetHingeParam(h, dParamVel, 37.0 * (0.0 - dJointGetHingeAngle(h)));
    dSpaceCollide(space, nullptr, &nearCallback);
    dWorldQuickStep(world, 0.0011);
    dJointGroupEmpty(contacts);
  };
  for (int i = 0; i < 300; ++i)
    substep();
  contact_count = 0;
  std::vector<double> t(steps);
  for (int i = 0; i < steps; ++i)
  {
    const auto a = std::chrono::steady_clock::now();
    substep();
    t[i] = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - a).count();
  }
  std::sort(t.begin(), t.end());
  std::printf(
      "ODE %d iterations, motors %d, stops %d, feedback %d: %.2f contacts per step, trunk at %.3f m; collide + "
      "quickstep %.1f us median, %.1f us p99\n",
      iterations, motors, stops, feedback, static_cast<double>(contact_count) / steps, dBodyGetPosition(trunk)[2],
      t[steps / 2], t[std::min<std::size_t>(steps - 1, steps * 99 / 100)]);
  dJointGroupDestroy(contacts);
  dSpaceDestroy(space);
  dWorldDestroy(world);
  dCloseODE();
  return 0;
}
