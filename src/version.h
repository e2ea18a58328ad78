/* version.h — program and solver version. The solver version enters every job ID:
 * bump RQ_SOLVER_VERSION whenever a change can alter any number a job writes, so old
 * results are never mistaken for new ones. */
#ifndef RQ_VERSION_H
#define RQ_VERSION_H
#define RQ_VERSION "0.5.1"
/* 2: the record window (manifest cut); 3: the loaded heights with preloads, the damped
 * bump stop, the 3D rail roll and m g h, forces at the contact points (issue "one
 * vehicle"); the manifest's or site file's content enters the ID beside the params; 4: KLU's
 * ordering by measured fill (AMD), the 2D model at BDF order 2 and atol 5e-8 m, the 3D
 * model's atol 3e-8 m and ten times it on the rails; 5: the 3D wheelsets' spin rates ten
 * times their tolerance; 6: the 3D contact in the rolled rail's frame with the relative
 * roll (as the 2D one), the 3D vehicle's atol back to 1e-8 m; 7: the 3D model at BDF
 * order 2 on the rigid and lumped tracks; the 2D tolerances under relative_roll = exact;
 * on the FE track the rails' roll at the vehicle's tolerance, the linear systems reduced
 * by their kinematic rows and the Jacobian refreshed every half element of travel (landed
 * just before 7); 8: relative_roll = exact the default of every params file, and a run
 * under first_order stops once a wheel rolls beyond 1 mrad relative to its rail; 9: the
 * FE track at BDF order 2, five Newton iterations a step and the rails' roll rates at ten
 * times their tolerance; 10: the FE track's Jacobian coupling at the wheels' place; 11:
 * valley_law = overlap in every params file (contact.h); 12: the FE track's rail slopes at
 * 27 / (4 Le) times the displacements' tolerance (model3d_fe.c; the 2D model and the
 * rigid and lumped tracks give solver-11's numbers bit for bit); 13: no CVODE restart at
 * roots that chatter (integrator_cvode.c; a run without 8 roots within 1 us gives
 * solver-12's numbers bit for bit, the 2D model's always); 14, 15: the tread's and flange's
 * bristles share a point's load within 0.05 rad of the flange-zone angle
 * (contact_zone_share), and the overlap law mixed the tops of a basin's normal overlap
 * (14: the width's fade in the force, 15: without it); 16: the shares alone (the mixing
 * withdrawn: 14 blew up a rig-2d run at the flange, 15 pumped energy into others): runs
 * whose contacts stay away from that angle, and the 3D model at speed (creep), give
 * solver-13's numbers bit for bit; 17: the 2D model's index samples within a step
 * interpolated between exact observations at the steps' ends (sample_knots.h): its
 * indices within 2.2e-6 of solver-16's over eleven jobs, the same steps; the 3D model
 * gives solver-16's numbers bit for bit.
 * A change that alters the numbers of only the jobs that give one key gets a line in
 * RQ_KEY_VERSIONS instead (key, its version): the ID of a job with that key takes the
 * version (job.c), every other job keeps its ID, where a new solver version would send
 * every queue's done jobs to stale/. initial_lateral_m, 0.5.1: the 3D run starts from
 * the equilibrium with the wheelsets held there (model3d_static.h). */
#define RQ_SOLVER_VERSION "solver-17"
#define RQ_KEY_VERSIONS {"initial_lateral_m", "lateral-seat-1"}
#endif
