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

SPHERIC test 2 under modified boundaries (cases/validation/spheric2_kleefsman.yaml, docs/loads.md):
tools/dualsphysics/Spheric2_mDBC_Def.xml is the case at dp 0.04 m with the bundled 3D settings,
and `spheric2-xml` writes it at another dp (the lattice's origin and the faces GenCase computes the
normals from move with dp). The comparison: the mean force on the box over the record's window,
its peak, the arrivals at H3, H2 and H1 (the first time the water stands 2 cm deep), beside the
record's:

    python tools/versus_dualsphysics.py spheric2-xml --dp 0.03 --out dsph/S2mdbc_Def.xml
    wine GenCase_win64.exe dsph/S2mdbc_Def dsph/S2mdbc -save:all
    DualSPHysics5.4CPU_linux64 -cpu -svres:0 dsph/S2mdbc dsph/s2
    taichisph run cases/validation/spheric2_kleefsman.yaml --set dp=0.03 --end 1.1 --set output.dir=out/s2
    python tools/versus_dualsphysics.py spheric2 --dualsphysics dsph/s2 --taichisph out/s2
"""
import argparse
import glob
import math
import os
import re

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


SPHERIC2_XML = os.path.join(os.path.dirname(os.path.abspath(__file__)), "dualsphysics", "Spheric2_mDBC_Def.xml")
SPHERIC2_BOX = ((0.6635, 0.8245), (0.295, 0.698), (0.0, 0.161))  # the box's extent, x, y, z [m]
SPHERIC2_TANK = (3.22, 1.0)  # the tank's length and width [m], walls outside 0 and these
SPHERIC2_GAUGES = {"H1": "H1_x0p496", "H2": "H2_x0p992", "H3": "H3_x1p488", "H4": "H4_x2p638"}


def spheric2_xml(dp):
    """Spheric2_mDBC_Def.xml at `dp`: the lattice from -6 dp, and the faces GenCase computes the
    normals from dp/2 in front of the boundary particles (the tank's interior box shrunk by dp/2;
    the hull of the box's particles, on the lattice, grown by dp/2; its foot on the floor's face).
    The box's particles are drawn on that hull itself: GenCase rounds a drawbox's corners to the
    nearest lattice point, so the box as measured (x 0.6635-0.8245) would give a column at x 0.84
    at dp 0.04, beyond the faces' hull, whose particles' normals point up or are zero."""
    text = open(SPHERIC2_XML).read()
    text = re.sub(r'<definition dp="[^"]*">', f'<definition dp="{dp:g}">', text)
    text = re.sub(r'<pointmin x="[^"]*" y="[^"]*" z="[^"]*" />',
                  '<pointmin x="{0:g}" y="{0:g}" z="{0:g}" />'.format(-6 * dp), text)
    hull = [(math.ceil(lo / dp - 1e-9) * dp, math.floor(hi / dp + 1e-9) * dp) for lo, hi in SPHERIC2_BOX]
    half = dp / 2
    far = [math.ceil(length / dp - 1e-9) * dp for length in SPHERIC2_TANK]  # the far walls' first layers
    faces = [((half, half, half), (far[0] - dp, far[1] - dp, 1.0)),
             ((hull[0][0] - half, hull[1][0] - half, half),
              (hull[0][1] - hull[0][0] + dp, hull[1][1] - hull[1][0] + dp, hull[2][1]))]
    normals = text[text.index('<list name="GeometryForNormals">'):text.index("</list>")]
    boxes = iter(faces)

    def placed(match):
        (px, py, pz), (sx, sy, sz) = next(boxes)
        return (f'<point x="{px:g}" y="{py:g}" z="{pz:g}" />{match.group(1)}'
                f'<size x="{sx:g}" y="{sy:g}" z="{sz:g}" />')
    normals_at_dp = re.sub(r'<point [^/]*/>(\s*)<size [^/]*/>', placed, normals)
    text = text.replace(normals, normals_at_dp)
    (x0, x1), (y0, y1), (z0, z1) = hull
    mainlist = text[text.index("<mainlist>"):text.index("</mainlist>")]
    *_, box = re.finditer(r'<point [^/]*/>(\s*)<size [^/]*/>', mainlist)  # the box is drawn last
    on_hull = (f'<point x="{x0:g}" y="{y0:g}" z="{z0:g}" />{box.group(1)}'
               f'<size x="{x1 - x0:g}" y="{y1 - y0:g}" z="{z1 - z0:g}" />')
    text = text.replace(mainlist, mainlist[:box.start()] + on_hull + mainlist[box.end():])
    return text


def spheric2(args):
    """The force on the box and the arrivals, DualSPHysics beside taichisph and the record."""
    from taichisph.validation.measures import SPHERIC2_FACE, SPHERIC2_LOAD_WINDOW, first_time, spheric2_experiment

    experiment, measured = spheric2_experiment()
    (start, end), (width, height) = SPHERIC2_LOAD_WINDOW, SPHERIC2_FACE
    record = (experiment["t"] >= start) & (experiment["t"] < end)
    force = -np.mean([experiment[p][record].mean() for p in ("P1", "P2", "P3", "P4")]) * width * height
    theirs = np.genfromtxt(os.path.join(args.dualsphysics, "GaugesForce_Fbox.csv"), delimiter=";", skip_header=1)
    ours = np.genfromtxt(os.path.join(args.taichisph, "gauges.csv"), delimiter=",", names=True)
    runs = {"DualSPHysics": (theirs[:, 0], theirs[:, 2], {k: dualsphysics_surface(args.dualsphysics, name)
                                                          for k, name in SPHERIC2_GAUGES.items()}),
            "taichisph": (ours["time"], ours["F_box_x"], {k: (ours["time"], ours[k]) for k in SPHERIC2_GAUGES})}
    print(f"force: mean over {start:g}-{end:g} s (the record's: P1-P4 averaged over the face, {width:g} x {height:g} m); "
          "arrivals: first t with the water 2 cm deep")
    print("| measure | record | DualSPHysics | taichisph |")
    print("|---|---|---|---|")
    rows = {"mean force on the box F_x [N]": [f"{force:.0f}"], "strongest force F_x [N]": ["-"]}
    for t, f, _ in runs.values():
        window = (t >= start) & (t < end)
        rows["mean force on the box F_x [N]"].append(f"{f[window].mean():.0f}")
        rows["strongest force F_x [N]"].append(f"{f[np.argmax(np.abs(f))]:.0f}")
    for name in ("H3", "H2", "H1"):
        label = f"{name} arrival [s]"
        rows[label] = [f"{measured[name + ' arrival']:.3f}"]
        for _, _, heights in runs.values():
            arrival = first_time(*heights[name], 0.02)
            rows[label].append("-" if arrival is None else f"{arrival:.3f}")
    for label, values in rows.items():
        print(f"| {label} | " + " | ".join(values) + " |")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("case", choices=["floating", "flume", "spheric2", "spheric2-xml"], help="which comparison")
    parser.add_argument("--dualsphysics", help="DualSPHysics' output folder")
    parser.add_argument("--taichisph", help="taichisph's output folder of the same case")
    parser.add_argument("--dp", type=float, default=0.04, help="spheric2-xml: the particle spacing [m]")
    parser.add_argument("--out", help="spheric2-xml: the XML file to write")
    parser.add_argument("--start", type=float, default=4.0,
                        help="floating: the window's start [s] (it ends with the runs)")
    args = parser.parse_args(argv)
    if args.case == "spheric2-xml":
        with open(args.out, "w") as f:
            f.write(spheric2_xml(args.dp))
        return None
    if not (args.dualsphysics and args.taichisph):
        parser.error(f"{args.case} compares two runs: give --dualsphysics and --taichisph")
    if args.case == "spheric2":
        return spheric2(args)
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
