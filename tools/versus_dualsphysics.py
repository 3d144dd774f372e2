"""taichisph against DualSPHysics on the same cases: a floating box in waves
(cases/floating_box2d.yaml: wave heights at the two gauges and the box's heave, surge and roll,
over a window of the run) and the wave flume (cases/wave_flume2d.yaml: wave heights at one and two
wavelengths, the period, the reflection).

tools/dualsphysics/FloatingBox2D_Def.xml is the same case for DualSPHysics 5.4: the same lattice
(its pointmin puts the particles where taichisph's boxes put them: the same 9,838 particles), the
same piston (DualSPHysics computes the same stroke, 0.0807 m), box, damping zone and settings
(dynamic boundaries and h = sqrt(2) dp, to which the bundled case's mDBC and coefh 1.5 are set
back, Wendland, symplectic, CFL 0.2, c0 from coefsound 20, Fourtakas diffusion 0.1, nu = 1e-6
m^2/s; DualSPHysics adds its SPS turbulence model to the laminar term, taichisph has none). Its floating
box is read back from its particle output (the 150 particles with ids 1763-1912, centroid and the
rotation that best maps their first positions onto the current ones).

    wine GenCase_win64.exe tools/dualsphysics/FloatingBox2D_Def dsph/FloatingBox2D -save:all
    DualSPHysics5.4CPU_linux64 -cpu -sv:csv -tmax:6 dsph/FloatingBox2D dsph/run
    taichisph run cases/floating_box2d.yaml --end 6 --set physics.coefh=1 --set physics.boundary=dbc \
        --set output.dir=out/fb6
    python tools/versus_dualsphysics.py floating --dualsphysics dsph/run --taichisph out/fb6 --start 4

The wave flume (cases/wave_flume2d.yaml) likewise: tools/dualsphysics/WaveFlume2D_Def.xml has the
same 9,678 particles, piston, damping zone, gauges and settings (its laminar viscosity without SPS,
ViscoTreatment 3, as ours). The measures are the validation's (flume_measures, taichisph/validation/measures.py):

    wine GenCase_win64.exe tools/dualsphysics/WaveFlume2D_Def dsph/WaveFlume2D -save:all
    DualSPHysics5.4CPU_linux64 -cpu -svres:0 -tmax:12 dsph/WaveFlume2D dsph/flume
    taichisph run cases/wave_flume2d.yaml --set output.dir=out/flume
    python tools/versus_dualsphysics.py flume --dualsphysics dsph/flume --taichisph out/flume
"""
import argparse
import glob
import os

import numpy as np

FLOATING_IDS = (1763, 1912)  # the box's particle ids in DualSPHysics' numbering (fixed, moving, floating)


def dualsphysics_box(folder):
    """(times, centres (T, 2), roll angles) of the floating box from DualSPHysics' PartCsv files."""
    parts = np.genfromtxt(os.path.join(folder, "RunPARTs.csv"), delimiter=";", skip_header=1, usecols=(0, 1))
    times = dict(zip(parts[:, 0].astype(int), parts[:, 1]))  # part number -> simulated time
    centres, angles, first = [], [], None
    paths = sorted(glob.glob(os.path.join(folder, "data", "PartCsv_*.csv")))
    for path in paths:
        data = np.genfromtxt(path, delimiter=";", skip_header=1, usecols=(0, 2, 3))
        box = data[(data[:, 2] >= FLOATING_IDS[0]) & (data[:, 2] <= FLOATING_IDS[1])]
        box = box[np.argsort(box[:, 2])][:, :2]
        centre = box.mean(axis=0)
        arm = box - centre
        first = arm if first is None else first
        angles.append(np.arctan2((first[:, 0] * arm[:, 1] - first[:, 1] * arm[:, 0]).sum(), (first * arm).sum()))
        centres.append(centre)
    numbers = [int(os.path.basename(p)[len("PartCsv_"):-len(".csv")]) for p in paths]
    return np.array([times[n] for n in numbers]), np.array(centres), np.array(angles)


def dualsphysics_surface(folder, name):
    """(times, surface heights) of DualSPHysics' swl gauge `name`."""
    swl = np.genfromtxt(os.path.join(folder, f"GaugesSWL_{name}.csv"), delimiter=";", skip_header=1)
    return swl[:, 0], swl[:, 3]


def flume(args):
    from taichisph.validation.measures import FLUME_H, flume_measures

    ours = np.genfromtxt(os.path.join(args.taichisph, "gauges.csv"), delimiter=",", names=True)
    mine = flume_measures(ours["time"], ours)
    t, _ = dualsphysics_surface(args.dualsphysics, "H_1L")
    theirs = flume_measures(t, {name: np.interp(t, *dualsphysics_surface(args.dualsphysics, name))
                                for name in ("H_1L", "H_2L", "H_a", "H_b")})
    print(f"wave heights: the mean of the whole waves' (target {FLUME_H:g} m); period at one wavelength (1.4 s)")
    print("| measure | DualSPHysics | taichisph |")
    print("|---|---|---|")
    for key, label in (("H_1L", "wave height at 1L [m]"), ("H_2L", "wave height at 2L [m]"),
                       ("period", "period at 1L [s]"), ("reflection", "reflection coefficient")):
        print(f"| {label} | {theirs[key]:.4f} | {mine[key]:.4f} |")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("case", choices=["floating", "flume"], help="which comparison")
    parser.add_argument("--dualsphysics", required=True, help="DualSPHysics' output folder")
    parser.add_argument("--taichisph", required=True, help="taichisph's output folder of the same case")
    parser.add_argument("--start", type=float, default=4.0,
                        help="floating: the window's start [s] (it ends with the runs)")
    args = parser.parse_args(argv)
    if args.case == "flume":
        return flume(args)
    gauges = np.genfromtxt(os.path.join(args.taichisph, "gauges.csv"), delimiter=",", names=True)
    bodies = np.genfromtxt(os.path.join(args.taichisph, "bodies.csv"), delimiter=",", names=True)
    print(f"window: t >= {args.start:g} s; wave heights crest to trough (target 0.1 m), motions' ranges")
    print("| measure | DualSPHysics | taichisph |")
    print("|---|---|---|")
    for name in ("H_up", "H_down"):
        swl = np.genfromtxt(os.path.join(args.dualsphysics, f"GaugesSWL_{name}.csv"), delimiter=";", skip_header=1)
        theirs = swl[swl[:, 0] >= args.start, 3]
        ours = gauges[name][gauges["time"] >= args.start]
        print(f"| wave height at {name} [m] | {np.ptp(theirs):.4f} | {np.ptp(ours):.4f} |")
    t, centre, angle = dualsphysics_box(args.dualsphysics)
    late, ours_late = t >= args.start, bodies["time"] >= args.start
    for label, theirs, ours in (("heave range [m]", centre[late, 1], bodies["box_y"][ours_late]),
                                ("surge range [m]", centre[late, 0], bodies["box_x"][ours_late]),
                                ("roll range [rad]", angle[late], bodies["box_angle"][ours_late])):
        print(f"| {label} | {np.ptp(theirs):.4f} | {np.ptp(ours):.4f} |")
    print(f"| surge drift at the end [m] | {centre[-1, 0] - centre[0, 0]:.4f} | "
          f"{bodies['box_x'][-1] - bodies['box_x'][0]:.4f} |")
    print(f"| mean heave position [m] | {centre[late, 1].mean():.4f} | {bodies['box_y'][ours_late].mean():.4f} |")


if __name__ == "__main__":
    main()
