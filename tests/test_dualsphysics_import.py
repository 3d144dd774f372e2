"""`taichisph import` (taichisph/config/dualsphysics.py): DualSPHysics case definitions (GenCase XML)
read key by key into taichisph cases whose particles are GenCase's, every element left out named.

The XML here is written for these tests in GenCase's format; tools/dualsphysics/*_Def.xml are the
side-by-side cases of docs/dualsphysics.md, written by us for the bundled flumes."""
import itertools
import math
import os

import numpy as np
import pytest

import taichisph as ts
from conftest import ROOT, case_path, taichisph_cli
from taichisph.config.dualsphysics import Importer, ImportError_
from taichisph.geometry.particles import BOUNDARY, FLUID, build_particles

# A 2D dam break in GenCase's format (x-z plane): a column of water in a tank drawn by its faces, a
# solid block on the floor (its lowest points on the floor's plane: the wall's in taichisph), a
# void box, a block moving for a second, and elements taichisph does not carry over (a cylinder,
# a chrono section, a density limit), each of which must be named.
DAMBREAK_XML = """<?xml version="1.0" encoding="UTF-8" ?>
<case>
  <casedef>
    <constantsdef>
      <gravity x="0" y="0" z="-9.81" />
      <rhop0 value="1000" />
      <rhopgradient value="2" />
      <hswl value="0" auto="true" />
      <gamma value="7" />
      <speedsystem value="0" auto="true" />
      <coefsound value="15" />
      <speedsound value="0" auto="true" />
      <coefh value="1.2" />
      <_hdp value="2" />
      <cflnumber value="0.25" />
    </constantsdef>
    <mkconfig boundcount="240" fluidcount="9" />
    <geometry>
      <definition dp="0.05">
        <pointmin x="-0.13" y="1" z="-0.11" />
        <pointmax x="2" y="1" z="1" />
      </definition>
      <commands>
        <mainlist>
          <setshapemode>dp | bound</setshapemode>
          <setdrawmode mode="full" />
          <setmkfluid mk="0" />
          <drawbox><boxfill>solid</boxfill><point x="0" y="0" z="0" /><size x="0.42" y="1" z="0.61" /></drawbox>
          <setmkbound mk="0" />
          <drawbox><boxfill>bottom | left | right | top</boxfill><point x="0" y="0" z="0" /><size x="1.6" y="1" z="0.8" /></drawbox>
          <setmkvoid />
          <drawbox><boxfill>solid</boxfill><point x="1.2" y="0" z="0.5" /><size x="0.1" y="1" z="0.1" /></drawbox>
          <setmkbound mk="1" />
          <drawbox><boxfill>solid</boxfill><point x="0.9" y="0" z="0" /><size x="0.22" y="1" z="0.13" /></drawbox>
          <drawcylinder radius="0.05"><point x="1.3" y="0" z="0.3" /><point x="1.3" y="1" z="0.3" /></drawcylinder>
          <shapeout file="" />
        </mainlist>
      </commands>
    </geometry>
    <motion>
      <objreal ref="1"><begin mov="1" start="0" /><mvrect id="1" duration="1"><vel x="0.1" y="0" z="0" /></mvrect></objreal>
    </motion>
  </casedef>
  <execution>
    <special>
      <gauges>
        <default><computedt value="0.002" /></default>
        <swl name="H1"><masslimit coef="0.5" /><point0 x="0.8" y="0" z="0" /><point2 x="0.8" y="0" z="0.7" /></swl>
        <velocity name="U1"><point x="0.3" y="0" z="0.1" /></velocity>
        <force name="F1"><target mkbound="1" /></force>
      </gauges>
      <chrono />
    </special>
    <parameters>
      <parameter key="StepAlgorithm" value="1" />
      <parameter key="VerletSteps" value="30" />
      <parameter key="Kernel" value="1" />
      <parameter key="ViscoTreatment" value="1" />
      <parameter key="Visco" value="0.05" />
      <parameter key="ViscoBoundFactor" value="2" />
      <parameter key="DensityDT" value="1" />
      <parameter key="DensityDTvalue" value="0.2" />
      <parameter key="Shifting" value="0" />
      <parameter key="RigidAlgorithm" value="1" />
      <parameter key="CoefDtMin" value="0.05" />
      <parameter key="TimeMax" value="1.5" />
      <parameter key="TimeOut" value="0.01" />
      <parameter key="PartsOutMax" value="0.02" />
      <parameter key="RhopOutMin" value="500" />
      <parameter key="RhopOutMax" value="1300" />
      <simulationdomain>
        <posmin x="default" y="default" z="default" />
        <posmax x="default" y="default" z="default + 50%" />
      </simulationdomain>
    </parameters>
  </execution>
</case>
"""


FACE_PLANES = {2: {"left": (0, 0), "right": (0, 1), "bottom": (1, 0), "top": (1, 1)},
               3: {"left": (0, 0), "right": (0, 1), "front": (1, 0), "back": (1, 1), "bottom": (2, 0), "top": (2, 1)}}


def gencase_lattice(pointmin, dp, draws):
    """GenCase's particles, independently of the importer: {lattice index: kind} of `draws`
    ((kind fluid/bound/void, lo, hi, faces or None for solid) in drawing order; in 2D in the x-z
    plane): a box takes the lattice planes nearest its corners, a solid all the points between
    them, a box drawn by its faces the points on those faces, and a point drawn twice is the later
    shape's."""
    owner, planes = {}, FACE_PLANES[len(pointmin)]
    for kind, lo, hi, faces in draws:
        i0 = [math.floor((v - p) / dp + 0.5 + 1e-9) for v, p in zip(lo, pointmin)]
        i1 = [math.floor((v - p) / dp + 0.5 + 1e-9) for v, p in zip(hi, pointmin)]
        for index in itertools.product(*(range(a, b + 1) for a, b in zip(i0, i1))):
            on = {f: index[a] == (i1 if side else i0)[a] for f, (a, side) in planes.items()}
            if faces is None or any(on[f] for f in faces):
                if kind == "void":
                    owner.pop(index, None)
                else:
                    owner[index] = kind
    return owner


@pytest.fixture
def dambreak(tmp_path):
    path = tmp_path / "Dambreak2D_Def.xml"
    path.write_text(DAMBREAK_XML)
    return path


AXIS_Y = '<axisp1 x="1" y="0" z="0.1" /><axisp2 x="1" y="1" z="0.1" />'  # +y through x = 1, z = 0.1


def with_objreal(dambreak, objreal):
    """The dam break's XML with its moving block's objreal replaced by `objreal` ('' for none)."""
    xml = dambreak.read_text()
    start, end = xml.index("<objreal"), xml.index("</objreal>") + len("</objreal>")
    dambreak.write_text(xml[:start] + objreal + xml[end:])


def test_a_dam_break_imports_key_by_key(dambreak):
    imported = Importer(str(dambreak))
    case = imported.case
    assert (case["name"], case["dim"], case["dp"]) == ("Dambreak2D", 2, 0.05)
    assert case["physics"] == {"gravity": [0.0, -9.81], "rho0": 1000.0, "gamma": 7.0, "coefsound": 15.0, "coefh": 1.2,
                               "kernel": "cubic", "viscosity": {"type": "artificial", "alpha": 0.05, "boundary_factor": 2.0},
                               "density_diffusion": {"type": "molteni", "delta": 0.2}}
    assert case["solver"] == {"cfl": 0.25, "integrator": "verlet", "verlet_euler_every": 30, "max_excluded": 0.02}
    assert case["time"] == {"end": 1.5, "output_every": 0.01, "gauge_every": 0.002}
    # GenCase's planes: x = -0.13 + 0.05 i, z = -0.11 + 0.05 j; the tank's walls on x = 0.02 and 1.62,
    # z = -0.01 and 0.79; the water from x = 0.07 to 0.42 and z = 0.04 to 0.59 (its planes on the
    # walls are theirs); the block's from 0.92 to 1.12 and 0.04 to 0.14 (the floor keeps z = -0.01);
    # each taichisph box spans its points' cells, dp/2 beyond them
    water, tank, block = case["geometry"]
    assert water == {"fluid": {"box": {"min": [0.045, 0.015], "max": [0.445, 0.615]}}, "name": "mkfluid0"}
    assert tank == {"boundary": {"tank": {"min": [0.045, 0.015], "max": [1.595, 0.765]}, "layers": 1}, "name": "mkbound0"}
    assert block == {"boundary": {"box": {"min": [0.895, 0.015], "max": [1.145, 0.165]}}, "name": "mkbound1",
                     "motion": {"type": "linear", "velocity": [0.1, 0.0], "stop": 1.0}}
    assert case["gauges"] == [{"type": "height", "name": "H1", "at": [0.8]},
                              {"type": "velocity", "name": "U1", "at": [0.3, 0.1]},
                              {"type": "force", "name": "F1", "body": "mkbound1"}]
    assert case["domain"] == {"min": [-0.005, -0.035], "max": [1.645, 1.215]}  # z: default + 50 % of 0.8 m


def test_every_element_not_carried_over_is_named_once(dambreak):
    dropped = Importer(str(dambreak)).dropped
    for element in ("mainlist/setshapemode[0]", "mainlist/drawbox[7]: a void box", "mainlist/drawcylinder[10]",
                    "mainlist/shapeout[11]", "special/chrono", "parameter RhopOutMin: 500"):
        assert sum(line.startswith(element) for line in dropped) == 1, (element, dropped)
    assert len(dropped) == 6, dropped
    assert not any("_hdp" in line or "RhopOutMax" in line or "CoefDtMin" in line for line in dropped)


def test_the_imported_particles_are_gencases(dambreak, tmp_path):
    imported = Importer(str(dambreak))
    out = tmp_path / "dambreak.yaml"
    out.write_text(imported.yaml())
    particles = build_particles(ts.load_case(str(out)))
    owner = gencase_lattice([-0.13, -0.11], 0.05,
                            [("fluid", [0, 0], [0.42, 0.61], None), ("bound", [0, 0], [1.6, 0.8], ["bottom", "left", "right", "top"]),
                             ("void", [1.2, 0.5], [1.3, 0.6], None), ("bound", [0.9, 0], [1.12, 0.13], None)])
    for kind, label in ((FLUID, "fluid"), (BOUNDARY, "bound")):
        expected = np.array([i for i, k in owner.items() if k == label]) * 0.05 + [-0.13, -0.11]
        expected, ours = (a[np.lexsort(np.round(a, 6).T[::-1])] for a in (expected, particles.pos[particles.kind == kind]))
        assert ours.shape == expected.shape, label
        np.testing.assert_allclose(ours, expected, atol=1e-6, err_msg=label)


def test_water_poured_by_a_fillbox_is_the_water_drawn_as_a_box(dambreak, tmp_path):
    """The dam break's column poured from a seed into the tank after it is drawn (fillbox, modefill
    void) fills GenCase's same points as the box drawn before the tank; around a block standing in
    the pour the water is the box less the block; a fill that is not a box is named."""
    xml = dambreak.read_text()
    column = '<drawbox><boxfill>solid</boxfill><point x="0" y="0" z="0" /><size x="0.42" y="1" z="0.61" /></drawbox>'
    pour = ('<setmkfluid mk="0" /><fillbox x="0.2" y="0" z="0.2"><modefill>void</modefill><point x="0" y="0" z="0" />'
            '<size x="0.42" y="1" z="0.61" /></fillbox>')
    poured = xml.replace(column, "").replace("<drawcylinder", pour + "<drawcylinder")
    path = tmp_path / "Poured_Def.xml"
    path.write_text(poured)
    cases = []
    for source in (dambreak, path):
        out = tmp_path / f"{source.stem}.yaml"
        out.write_text(Importer(str(source)).yaml())
        cases.append(build_particles(ts.load_case(str(out))))
    drawn, filled = (p.pos[p.kind == FLUID] for p in cases)
    assert len(filled) == len(drawn) == 8 * 12
    np.testing.assert_allclose(*(a[np.lexsort(np.round(a, 6).T[::-1])] for a in (filled, drawn)), atol=1e-9)
    pier = '<setmkbound mk="3" /><drawbox><boxfill>solid</boxfill><point x="0.2" y="0" z="0" /><size x="0.1" y="1" z="0.1" /></drawbox>'
    path.write_text(poured.replace("<setmkfluid mk=\"0\" /><fillbox", pier + "<setmkfluid mk=\"0\" /><fillbox"))
    (tmp_path / "pier.yaml").write_text(Importer(str(path)).yaml())
    around = build_particles(ts.load_case(str(tmp_path / "pier.yaml")))
    assert np.sum(around.kind == FLUID) == 8 * 12 - 3 * 2  # the block's 3 x 3 points, but the floor's row, were water
    # a step drawn by its top and right faces only: the water cannot reach the empty points inside it
    step = ('<setmkbound mk="3" /><drawbox><boxfill>top | right</boxfill><point x="0" y="0" z="0" /><size x="0.2" y="1" z="0.15" /></drawbox>')
    path.write_text(poured.replace("<setmkfluid mk=\"0\" /><fillbox", step + "<setmkfluid mk=\"0\" /><fillbox"))
    with pytest.raises(ImportError_, match=r"no fluid drawn .*fillbox\[\d+\]: a fill whose water is not a box less the bodies"):
        Importer(str(path))


def test_the_bundled_side_by_side_flume_imports_as_the_case_it_mirrors():
    """tools/dualsphysics/FloatingBox2D_Def.xml is cases/floating_box2d.yaml for GenCase (walls
    as solid boxes, the box a floating body, a piston, a damping zone): the imported case has the
    hand-written one's water, piston, box, damping and gauges, and its 9,838 particles."""
    imported = Importer(os.path.join(ROOT, "tools", "dualsphysics", "FloatingBox2D_Def.xml"))
    case = imported.case
    ours = ts.load_case(case_path("floating_box2d.yaml"))
    by_name = {g.name: g for g in ours.geometry}
    water, floor, left, right, paddle, box = case["geometry"]
    assert water["fluid"]["box"] == {"min": [0.0, 0.0], "max": [8.0, 0.4]}
    assert (water["fluid"]["box"]["min"], water["fluid"]["box"]["max"]) == (by_name["water"].shape.min, by_name["water"].shape.max)
    assert paddle["boundary"]["box"] == {"min": [-0.1, 0.0], "max": [0.0, 0.8]}
    assert paddle["motion"] == {"type": "piston", "wave_height": 0.1, "period": 1.2, "depth": 0.4, "ramp": 2.0}
    assert box == {"floating": {"box": {"min": [2.34, 0.3], "max": [2.64, 0.5]}}, "name": "mkbound50", "density": 500.0}
    assert (box["floating"]["box"]["min"], box["floating"]["box"]["max"]) == (by_name["box"].shape.min, by_name["box"].shape.max)
    assert case["damping"] == [{"from": [6.0, 0.0], "to": [8.0, 0.0], "strength": 10.0}]
    assert [(g["name"], g["at"]) for g in case["gauges"]] == [("H_up", [1.5]), ("H_down", [3.5])]
    assert case["physics"]["viscosity"] == {"type": "laminar_sps", "nu": 1e-6}
    assert imported.dropped == ["mainlist/setshapemode[0]: shape output for viewing (taichisph check --preview "
                                "writes the particles instead)",
                                "mainlist/shapeout[12]: shape output for viewing (taichisph check --preview writes "
                                "the particles instead)"]
    hand = build_particles(ts.load_case(case_path("floating_box2d.yaml"), {"physics.boundary": "dbc", "physics.coefh": 1.0}))
    path = os.path.join(os.path.dirname(case_path("floating_box2d.yaml")), "_imported_floating_box2d.yaml")
    try:
        with open(path, "w") as f:
            f.write(imported.yaml())
        mine = build_particles(ts.load_case(path))
    finally:
        os.remove(path)
    assert (mine.n, mine.n_fluid) == (hand.n, hand.n_fluid) == (9838, 7925)


def test_a_chain_of_motions_is_unrolled_to_the_runs_end(dambreak):
    """mvrect for 0.4 s, a 0.1 s wait, back to the first (a loop) from t = 0.2 s, to TimeMax 1.5 s:
    linear segments from 0.2, 0.7 and 1.2 s; an mvrot about the y axis in 2D is a clockwise
    rotation in taichisph's x-y plane (about +y, x turns towards -z), in rad/s; a path from a file
    (mvpathfile, not read) is named."""
    chain = ('<objreal ref="1"><begin mov="1" start="0.2" /><mvrect id="1" duration="0.4" next="2"><vel x="0.1" y="0" z="0.2" />'
             '</mvrect><wait id="2" duration="0.1" next="1" /></objreal>')
    with_objreal(dambreak, chain)
    motion = Importer(str(dambreak)).case["geometry"][2]["motion"]
    assert motion == [{"type": "linear", "velocity": [0.1, 0.2], "start": t0, "stop": t1}
                      for t0, t1 in ((0.2, 0.6), (0.7, 1.1), (1.2, 1.5))]
    with_objreal(dambreak, f'<objreal ref="1"><begin mov="1" start="0" /><mvrot id="1" duration="1"><vel ang="90" />'
                           f'{AXIS_Y}</mvrot></objreal>')
    assert Importer(str(dambreak)).case["geometry"][2]["motion"] == {"type": "rotation", "omega": -math.pi / 2,
                                                                     "centre": [1.0, 0.1], "stop": 1.0}
    with_objreal(dambreak, '<objreal ref="1"><begin mov="1" start="0" /><mvpathfile id="1" duration="1" /></objreal>')
    imported = Importer(str(dambreak))
    assert "motion" not in imported.case["geometry"][2]
    assert any(line.startswith("motion/objreal[0]/mvpathfile[id 1]: not read yet") for line in imported.dropped)


def test_sinusoids_keep_their_phase_from_one_segment_to_the_next(dambreak, tmp_path):
    """mvrectsinu (2 Hz, 0.05 m along x, phase 90 degrees) for 0.3 s then one without a phase,
    which goes on from 90 + 360 x 2 x 0.3 degrees, as DualSPHysics does; mvrotsinu (0.5 Hz, 10
    degrees about +y) in taichisph's sense (clockwise in x-y), in radians; axes of different
    frequencies are named."""
    rect = ('<objreal ref="1"><begin mov="1" start="0" />'
            '<mvrectsinu id="1" duration="0.3" next="2"><freq x="2" y="0" z="0" /><ampl x="0.05" y="0" z="0" />'
            '<phase x="90" y="0" z="0" /></mvrectsinu>'
            '<mvrectsinu id="2" duration="0.5"><freq x="2" y="0" z="0" /><ampl x="0.05" y="0" z="0" /></mvrectsinu></objreal>')
    with_objreal(dambreak, rect)
    imported = Importer(str(dambreak))
    first, second = imported.case["geometry"][2]["motion"]
    (tmp_path / "sinus.yaml").write_text(imported.yaml())
    assert [m.type for m in ts.load_case(str(tmp_path / "sinus.yaml")).geometry[2].motion] == ["sinusoidal"] * 2
    assert first == {"type": "sinusoidal", "amplitude": [0.05, 0.0], "period": 0.5, "phase": round(math.pi / 2, 12), "stop": 0.3}
    assert second["start"] == 0.3 and second["stop"] == 0.8
    assert second["phase"] == pytest.approx(math.pi / 2 + 2 * math.pi * 2 * 0.3, abs=1e-12)
    with_objreal(dambreak, f'<objreal ref="1"><begin mov="1" start="0" /><mvrotsinu id="1" duration="2">{AXIS_Y}'
                           '<freq v="0.5" /><ampl v="10" /><phase v="0" /></mvrotsinu></objreal>')
    assert Importer(str(dambreak)).case["geometry"][2]["motion"] == {
        "type": "sinusoidal", "angle": -math.radians(10), "centre": [1.0, 0.1], "period": 2.0, "phase": 0.0, "stop": 1.5}
    skew = rect.replace('<freq x="2" y="0" z="0" /><ampl x="0.05" y="0" z="0" /><phase',
                        '<freq x="2" y="0" z="1" /><ampl x="0.05" y="0" z="0.02" /><phase', 1)
    with_objreal(dambreak, skew)
    imported = Importer(str(dambreak))
    assert "motion" not in imported.case["geometry"][2]
    assert any("do not share one frequency" in line for line in imported.dropped)


def test_a_floating_body_keeps_its_mass_centre_inertia_freedom_and_start(dambreak, tmp_path):
    """massbody, center, inertia, translationDOF (in 2D: x free, z held), rotationDOF (about y held),
    velini and omegaini (about y: clockwise in taichisph's x-y plane) on mkbound 1, read into a
    floating entry that loads as a case."""
    floating = ('<floatings><floating mkbound="1"><massbody value="12.5" /><center x="1.0" y="0" z="0.09" />'
                '<inertia x="0" y="0.05" z="0" /><translationDOF x="1" y="1" z="0" /><rotationDOF x="1" y="0" z="1" />'
                '<velini x="0.1" y="0" z="0" /><omegaini x="0" y="0.5" z="0" /></floating></floatings>')
    xml = dambreak.read_text()
    xml = xml.replace("<motion>", floating + "<motion>")
    start, end = xml.index("<objreal"), xml.index("</objreal>") + len("</objreal>")
    dambreak.write_text(xml[:start] + xml[end:])
    imported = Importer(str(dambreak))
    block = imported.case["geometry"][2]
    assert block == {"floating": {"box": {"min": [0.895, 0.015], "max": [1.145, 0.165]}, "velocity": [0.1, 0.0], "omega": -0.5},
                     "name": "mkbound1", "mass": 12.5, "centre": [1.0, 0.09], "inertia": 0.05,
                     "constraints": {"translate": ["x"], "rotate": []}}
    out = tmp_path / "floating.yaml"
    out.write_text(imported.yaml())
    case = ts.load_case(str(out))
    assert case.geometry[2].role == "floating" and case.geometry[2].mass == 12.5


def flume_paddle(tmp_path, paddle, name):
    """tools/dualsphysics/WaveFlume2D_Def.xml with its piston replaced by `paddle` (XML), imported:
    (the Importer, the paddle's entry)."""
    xml = open(os.path.join(ROOT, "tools", "dualsphysics", "WaveFlume2D_Def.xml")).read()
    start, end = xml.index("<piston>"), xml.index("</piston>") + len("</piston>")
    path = tmp_path / f"{name}_Def.xml"
    path.write_text(xml[:start] + paddle + xml[end:])
    imported = Importer(str(path))
    return imported, next(e for e in imported.case["geometry"] if e["name"] == "mkbound10")


# a JONSWAP sea from a piston (its mkbound the side-by-side flume's paddle)
SEA_XML = ('<piston_spectrum><mkbound value="10" /><depth value="0.4" /><pistondir x="1" y="0" z="0" />'
           '<spectrum value="jonswap" /><discretization value="stretched" /><waveheight value="0.08" />'
           '<waveperiod value="1.4" /><peakcoef value="3.3" /><waves value="64" /><randomseed value="7" />'
           '<serieini value="0" /><ramptime value="2.8" /><duration value="0" /></piston_spectrum>')


def test_an_irregular_piston_makes_the_same_spectrum(tmp_path):
    """tools/dualsphysics/WaveFlume2D_Def.xml with its regular piston swapped for a JONSWAP sea:
    a piston_spectrum of the same Hs, Tp, gamma, components and seed, its ramp time in peak
    periods, noted (the same spectrum, not DualSPHysics' record); it loads as a case."""
    imported, paddle = flume_paddle(tmp_path, SEA_XML, "Sea")
    assert paddle["motion"] == {"type": "piston_spectrum", "significant_height": 0.08, "peak_period": 1.4, "depth": 0.4,
                                "gamma": 3.3, "components": 64, "seed": 7, "ramp": 2.0}
    assert "the same spectrum, not DualSPHysics' record" in imported.yaml()
    out = tmp_path / "sea.yaml"
    out.write_text(imported.yaml())
    assert ts.load_case(str(out)).geometry[4].motion[0].type == "piston_spectrum"


def test_a_flap_hinges_where_gencase_puts_it_and_a_pistons_phase_is_in_units_of_pi(tmp_path):
    """WaveFlume2D_Def.xml's paddle as a flap (flapaxis at x = 0 on the floor, variabledraft -0.1:
    hinged 0.1 m above the floor, 0.3 m below the surface) and, separately, its piston with
    phase 0.5 (GenCase's units of pi: pi/2 rad)."""
    flap = ('<flap><mkbound value="10" /><waveorder value="1" /><depth value="0.4" /><variabledraft value="-0.1" />'
            '<flapaxis0 x="0" y="-1" z="0" /><flapaxis1 x="0" y="1" z="0" /><waveheight value="0.05" />'
            '<waveperiod value="1.4" /><ramp value="2" /></flap>')
    imported, paddle = flume_paddle(tmp_path, flap, "Flap")
    assert paddle["motion"] == {"type": "flap", "wave_height": 0.05, "period": 1.4, "depth": 0.4, "ramp": 2.0,
                                "centre": [0.0, 0.1], "hinge_depth": pytest.approx(0.3)}
    (tmp_path / "flap.yaml").write_text(imported.yaml())
    assert ts.load_case(str(tmp_path / "flap.yaml")).geometry[4].motion[0].type == "flap"
    xml = open(os.path.join(ROOT, "tools", "dualsphysics", "WaveFlume2D_Def.xml")).read()
    piston = xml[xml.index("<piston>"):xml.index("</piston>") + len("</piston>")]
    _, paddle = flume_paddle(tmp_path, piston.replace('<phase value="0" />', '<phase value="0.5" />'), "Phase")
    assert paddle["motion"]["phase"] == pytest.approx(math.pi / 2)


def test_an_irregular_flap_and_a_solitary_piston_import_as_their_paddles(tmp_path):
    """WaveFlume2D_Def.xml's paddle as a flap_spectrum (the flap's hinge 0.1 m above the floor, the
    piston_spectrum's sea) and as a piston_solitary of H = 0.08 m (Goring's first-order wave,
    noted); two solitary waves are named, not read. Each loads as a case."""
    hinge = '<variabledraft value="-0.1" /><flapaxis0 x="0" y="-1" z="0" /><flapaxis1 x="0" y="1" z="0" />'
    sea = SEA_XML.replace("piston_spectrum", "flap_spectrum").replace('<pistondir x="1" y="0" z="0" />', hinge)
    imported, paddle = flume_paddle(tmp_path, sea, "FlapSea")
    assert paddle["motion"] == {"type": "flap_spectrum", "significant_height": 0.08, "peak_period": 1.4, "depth": 0.4,
                                "gamma": 3.3, "components": 64, "seed": 7, "ramp": 2.0, "centre": [0.0, 0.1],
                                "hinge_depth": pytest.approx(0.3)}
    (tmp_path / "flapsea.yaml").write_text(imported.yaml())
    assert ts.load_case(str(tmp_path / "flapsea.yaml")).geometry[4].motion[0].type == "flap_spectrum"
    solitary = ('<piston_solitary><mkbound value="10" /><start value="0.5" /><depth value="0.4" />'
                '<pistondir x="1" y="0" z="0" /><theory value="2" /><waveheight value="0.08" /></piston_solitary>')
    imported, paddle = flume_paddle(tmp_path, solitary, "Solitary")
    assert paddle["motion"] == {"type": "solitary", "wave_height": 0.08, "depth": 0.4, "start": 0.5}
    assert "Goring's piston" in imported.yaml()
    (tmp_path / "solitary.yaml").write_text(imported.yaml())
    assert ts.load_case(str(tmp_path / "solitary.yaml")).geometry[4].motion[0].type == "solitary"
    two = solitary.replace('<waveheight value="0.08" />', '<wave waveheight="0.08" /><wave waveheight="0.05" />')
    imported, paddle = flume_paddle(tmp_path, two, "Two")
    assert "motion" not in paddle or paddle["motion"]["type"] != "solitary"
    assert any("2 solitary waves" in line for line in imported.dropped)


def test_an_accelerated_rotation_goes_on_from_the_speed_before(dambreak):
    """mvrot at 90 degrees/s for 0.5 s, then mvrotace at 20 degrees/s^2 with no velini for 0.5 s
    (it starts at the mvrot's speed), then another from where that one ends; about +y in 2D,
    so clockwise in taichisph's x-y plane, in rad/s and rad/s^2."""
    with_objreal(dambreak, '<objreal ref="1"><begin mov="1" start="0" />'
                           f'<mvrot id="1" duration="0.5" next="2"><vel ang="90" />{AXIS_Y}</mvrot>'
                           f'<mvrotace id="2" duration="0.5" next="3"><ace ang="20" />{AXIS_Y}</mvrotace>'
                           f'<mvrotace id="3" duration="0.5"><ace ang="-40" />{AXIS_Y}</mvrotace></objreal>')
    motion = Importer(str(dambreak)).case["geometry"][2]["motion"]
    degree = math.pi / 180
    assert motion == [
        {"type": "rotation", "omega": -90 * degree, "centre": [1.0, 0.1], "stop": 0.5},
        {"type": "rotation", "omega": -90 * degree, "acceleration": -20 * degree, "centre": [1.0, 0.1],
         "start": 0.5, "stop": 1.0},
        {"type": "rotation", "omega": pytest.approx(-100 * degree), "acceleration": 40 * degree, "centre": [1.0, 0.1],
         "start": 1.0, "stop": 1.5}]


@pytest.mark.parametrize("tag", ["mvfile", "mvpredef"])
def test_motions_from_files_become_tables_beside_the_case(dambreak, tmp_path, tag):
    """mvfile (or mvpredef, which DualSPHysics reads as it reads mvfile) from t = 0.2 s (a
    DualSPHysics data file: `#` lines, `;` between cells, its time and
    x, z in columns 0, 1 and 3 of 4) and then mvrotfile (time and angle in degrees about +y): two
    table motions whose files, written beside the case, hold each row's difference from the
    first, times on the run's clock, angles in radians in taichisph's sense (clockwise in x-y);
    the case loads with them."""
    folder = dambreak.parent
    (folder / "path.csv").write_text("# time;x;y;z\n0.0;1.0;0;2.0\n0.5;1.1;0;2.05\n1.0;1.3;0;2.0\n")
    (folder / "turn.csv").write_text("#time;angle\n0;10\n0.3;40\n")
    with_objreal(dambreak, '<objreal ref="1"><begin mov="1" start="0.2" />'
                           f'<{tag} id="1" duration="1" next="2"><file name="path.csv" fields="4" fieldtime="0" '
                           f'fieldx="1" fieldz="3" /></{tag}><mvrotfile id="2" duration="0.3" anglesunits="degrees">'
                           f'<file name="turn.csv" />{AXIS_Y}</mvrotfile></objreal>')
    out = tmp_path / "imported"
    out.mkdir()
    imported = Importer(str(dambreak), str(out))
    assert imported.case["geometry"][2]["motion"] == [
        {"type": "table", "file": "Dambreak2D_motion_0.csv", "start": 0.2, "stop": 1.2},
        {"type": "table", "of": "angle", "centre": [1.0, 0.1], "file": "Dambreak2D_motion_1.csv", "start": 1.2, "stop": 1.5}]
    imported.write_files()
    path = np.genfromtxt(out / "Dambreak2D_motion_0.csv", delimiter=",", names=True)
    np.testing.assert_allclose(path["time"], [0.2, 0.7, 1.2], atol=1e-12)
    np.testing.assert_allclose(path["dx"], [0, 0.1, 0.3], atol=1e-12)
    np.testing.assert_allclose(path["dz"], [0, 0.05, 0], atol=1e-12)
    turn = np.genfromtxt(out / "Dambreak2D_motion_1.csv", delimiter=",", names=True)
    np.testing.assert_allclose(turn["time"], [1.2, 1.5], atol=1e-12)
    np.testing.assert_allclose(turn["angle"], [0, -math.radians(30)], atol=1e-12)
    (out / "dambreak.yaml").write_text(imported.yaml())
    motions = ts.load_case(str(out / "dambreak.yaml")).geometry[2].motion
    assert [m.type for m in motions] == ["table", "table"]


def test_circular_motions_become_tables_of_the_reference_points_path(dambreak, tmp_path):
    """mvcir at 90 degrees/s about +y through (1, 0.1) for 1 s, its ref 0.2 m along x: the body
    moves without turning as ref does, a quarter circle clockwise in x-y, to (-0.2, -0.2); then
    mvcirace with no velini (on from 90 degrees/s) slowing by 90 degrees/s^2 for 1 s, its ref
    where the first left it: 33.75 degrees more in 0.5 s. Each a table
    sampled every degree; the case loads."""
    with_objreal(dambreak, '<objreal ref="1"><begin mov="1" start="0" />'
                           f'<mvcir id="1" duration="1" next="2"><vel ang="90" /><ref x="1.2" y="0" z="0.1" />{AXIS_Y}'
                           f'</mvcir><mvcirace id="2" duration="0.5"><ace ang="-90" /><ref x="1" y="0" z="-0.1" />'
                           f'{AXIS_Y}</mvcirace></objreal>')
    out = tmp_path / "imported"
    out.mkdir()
    imported = Importer(str(dambreak), str(out))
    assert imported.case["geometry"][2]["motion"] == [
        {"type": "table", "file": "Dambreak2D_motion_0.csv", "stop": 1.0},
        {"type": "table", "file": "Dambreak2D_motion_1.csv", "start": 1.0, "stop": 1.5}]
    imported.write_files()
    quarter = np.genfromtxt(out / "Dambreak2D_motion_0.csv", delimiter=",", names=True)
    assert len(quarter) == 91 and quarter["time"][[0, -1]].tolist() == [0.0, 1.0]
    np.testing.assert_allclose([quarter["dx"][-1], quarter["dz"][-1]], [-0.2, -0.2], atol=1e-12)
    half = len(quarter) // 2
    np.testing.assert_allclose([quarter["dx"][half], quarter["dz"][half]],
                               [0.2 * math.cos(math.pi / 4) - 0.2, -0.2 * math.sin(math.pi / 4)], atol=1e-12)
    slowing = np.genfromtxt(out / "Dambreak2D_motion_1.csv", delimiter=",", names=True)
    turned = math.pi / 2 * 0.5 - 0.5 * math.pi / 2 * 0.5 ** 2  # omega tau - alpha tau^2 / 2
    np.testing.assert_allclose([slowing["dx"][-1], slowing["dz"][-1]],
                               [-0.2 * math.sin(turned), 0.2 - 0.2 * math.cos(turned)], atol=1e-12)
    (out / "dambreak.yaml").write_text(imported.yaml())
    assert [m.type for m in ts.load_case(str(out / "dambreak.yaml")).geometry[2].motion] == ["table", "table"]


def test_bad_xml_is_refused_naming_the_element(tmp_path):
    bad = tmp_path / "Bad_Def.xml"
    bad.write_text(DAMBREAK_XML.replace('<rhop0 value="1000" />', '<rhop0 value="heavy" />'))
    with pytest.raises(ImportError_, match=r"rhop0: got 'heavy', expected a number"):
        Importer(str(bad))
    bad.write_text(DAMBREAK_XML.replace('<parameter key="TimeMax" value="1.5" />', ""))
    with pytest.raises(ImportError_, match="no parameter TimeMax"):
        Importer(str(bad))
    bad.write_text(DAMBREAK_XML.replace('key="Kernel" value="1"', 'key="Kernel" value="7"'))
    with pytest.raises(ImportError_, match=r"parameter Kernel: got '7', expected one of 1, 2"):
        Importer(str(bad))
    bad.write_text("<case><execution/></case>")
    with pytest.raises(ImportError_, match="expected a DualSPHysics case definition"):
        Importer(str(bad))


@pytest.mark.slow
def test_an_imported_case_runs_and_is_not_overwritten_unasked(dambreak, tmp_path):
    out = tmp_path / "dambreak.yaml"
    result = taichisph_cli("import", str(dambreak), "-o", str(out))
    assert result.returncode == 0, result.stderr
    assert "not carried over: special/chrono" in result.stderr and "6 elements not carried over" in result.stdout
    assert out.read_text().startswith("# Imported by taichisph import from Dambreak2D_Def.xml")
    again = taichisph_cli("import", str(dambreak), "-o", str(out))
    assert again.returncode == 2 and "--overwrite" in again.stderr
    run = taichisph_cli("run", str(out), "--end", "0.01", "--threads", "1", "--set", f"output.dir={tmp_path / 'run'}",
                        "--set", "output.frames=false", "--set", "output.vtk=false", "--set", "output.hdf5=false")
    assert run.returncode == 0, run.stderr
    gauges = np.genfromtxt(tmp_path / "run" / "gauges.csv", delimiter=",", names=True)
    assert set(gauges.dtype.names) == {"time", "H1", "U1_x", "U1_y", "F1_x", "F1_y"}
    assert len(gauges) == 6 and np.all(np.abs(gauges["U1_y"]) < 0.2)  # in the column, falling from rest


def cube_stl(path, lo, hi):
    """An ASCII STL of the box lo-hi: 12 triangles, normals outwards."""
    corners = np.array(list(itertools.product(*zip(lo, hi))))  # index = 4 x + 2 y + z
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    lines = ["solid cube"]
    for a, b, c, d in quads:
        for tri in ((a, b, c), (a, c, d)):
            p = corners[list(tri)]
            n = np.cross(p[1] - p[0], p[2] - p[0])
            lines += [f"facet normal {n[0]} {n[1]} {n[2]}", "outer loop"]
            lines += [f"vertex {x} {y} {z}" for x, y, z in p] + ["endloop", "endfacet"]
    path.write_text("\n".join(lines + ["endsolid cube"]) + "\n")


def tank_xml(structures):
    """The dam break's XML made 3D at dp 0.02 (pointmin y -0.13): a block of water in a 1.2 m x
    0.5 m x 0.5 m tank drawn by its faces, then `structures` (mainlist commands) drawn as mkbound
    2 and on, the force gauge on mkbound 2."""
    header, rest = DAMBREAK_XML.split("<mainlist>")
    xml = (header.replace('<pointmin x="-0.13" y="1" z="-0.11" />', '<pointmin x="-0.13" y="-0.13" z="-0.11" />')
                 .replace('dp="0.05"', 'dp="0.02"')
           + """<mainlist>
          <setmkfluid mk="0" />
          <drawbox><boxfill>solid</boxfill><point x="0" y="0" z="0" /><size x="0.42" y="0.5" z="0.3" /></drawbox>
          <setmkbound mk="0" />
          <drawbox><boxfill>bottom | left | right | front | back</boxfill><point x="0" y="0" z="0" /><size x="1.2" y="0.5" z="0.5" /></drawbox>
          """ + structures + """
        </mainlist>""" + rest.split("</mainlist>", 1)[1])
    return xml.replace('<target mkbound="1" />', '<target mkbound="2" />')


def test_an_stl_structure_imports_as_a_mesh_entry_with_the_particles_of_the_same_case_by_hand(tmp_path):
    """A 3D tank with a block of water and a pier from an STL file (autofill: a solid), moved into
    place: a boundary mesh entry (its file relative to the case written) with the particles of the
    same pier written by hand; a mesh placed by two transforms is named, not guessed."""
    stl = tmp_path / "pier.stl"
    cube_stl(stl, [0, 0, 0], [0.1, 0.1, 0.4])
    xml = tank_xml("""<setmkbound mk="2" />
          <drawfilestl file="pier.stl" autofill="true"><drawmove x="0.8" y="0.2" z="0" /></drawfilestl>""")
    path = tmp_path / "case" / "Pier_Def.xml"
    path.parent.mkdir()
    path.write_text(xml)
    stl.rename(path.parent / "pier.stl")
    out = tmp_path / "cases"
    out.mkdir()
    imported = Importer(str(path), str(out))
    pier = imported.case["geometry"][-1]
    assert pier == {"boundary": {"mesh": {"file": os.path.join("..", "case", "pier.stl"),
                                          "transform": {"translate": [0.8, 0.2, 0.0]}}, "solid": True}, "name": "mkbound2"}
    assert imported.case["gauges"][-1] == {"type": "force", "name": "F1", "body": "mkbound2"}
    (out / "pier.yaml").write_text(imported.yaml())
    mine = build_particles(ts.load_case(str(out / "pier.yaml")))
    hand = dict(imported.case, geometry=[
        {"fluid": {"box": {"min": [0.0, 0.0, 0.0], "max": [0.42, 0.5, 0.3]}}, "name": "water"},
        {"boundary": {"tank": {"min": [0.0, 0.0, 0.0], "max": [1.2, 0.5, 0.5]}, "open": "top", "layers": 1}, "name": "tank"},
        {"boundary": {"mesh": {"file": str(path.parent / "pier.stl"), "transform": {"translate": [0.8, 0.2, 0.0]}},
                      "solid": True}, "name": "mkbound2"}])
    import yaml
    (out / "hand.yaml").write_text(yaml.safe_dump(hand))
    theirs = build_particles(ts.load_case(str(out / "hand.yaml")))
    # the water is GenCase's (its points on the tank's walls the walls': a row fewer across the
    # tank than the same box by hand, 24 of 25), the pier the hand-written mesh's
    owner = gencase_lattice([-0.13, -0.13, -0.11], 0.02, [("fluid", [0, 0, 0], [0.42, 0.5, 0.3], None),
                                                          ("bound", [0, 0, 0], [1.2, 0.5, 0.5], ["bottom", "left", "right", "front", "back"])])
    assert mine.n_fluid == sum(k == "fluid" for k in owner.values()) == 21 * 24 * 15
    assert theirs.n_fluid == 21 * 25 * 15
    piers = [np.sum(p.body == 2) for p in (mine, theirs)]
    assert piers[0] == piers[1] == 5 * 5 * 20, piers  # the 0.1 x 0.1 x 0.4 m pier, filled
    twice = path.read_text().replace('<drawmove x="0.8" y="0.2" z="0" />', '<drawscale x="2" y="2" z="2" /><drawmove x="0.8" y="0.2" z="0" />')
    path.write_text(twice)
    again = Importer(str(path), str(out))
    assert any(line.startswith("mainlist/drawfilestl[5]: placed by drawscale, drawmove") for line in again.dropped)
    assert not any("mesh" in e["boundary"] for e in again.case["geometry"] if "boundary" in e)


def test_a_cylinder_and_a_sphere_import_as_closed_surfaces_filled_on_the_lattice(tmp_path, capsys):
    """A 3D tank with a vertical cylinder (a pier) and a sphere drawn by GenCase's drawcylinder and
    drawsphere: each a solid mesh entry whose closed surface `taichisph import` writes beside the
    case (an STL; facets within dp/20 of the shape), so its particles are the lattice points
    inside the true shape: every point deeper than dp/20 inside it, none farther than dp/20
    outside. The cylinder's mask is named, not read; a surface already there is not replaced
    unasked."""
    from taichisph.cli import main

    xml = tank_xml("""<setmkbound mk="2" />
          <drawcylinder radius="0.08" mask="1"><point x="0.8" y="0.25" z="0" /><point x="0.8" y="0.25" z="0.4" /></drawcylinder>
          <setmkbound mk="3" />
          <drawsphere radius="0.07"><point x="1.05" y="0.25" z="0.2" /></drawsphere>""")
    path = tmp_path / "Pier_Def.xml"
    path.write_text(xml)
    out = tmp_path / "cases" / "pier.yaml"
    out.parent.mkdir()
    assert main(["import", str(path), "-o", str(out)]) in (0, None)
    imported = Importer(str(path), str(out.parent))
    assert imported.case["geometry"][-2:] == [
        {"boundary": {"mesh": {"file": "Pier_mkbound2_0.stl"}, "solid": True}, "name": "mkbound2"},
        {"boundary": {"mesh": {"file": "Pier_mkbound3_1.stl"}, "solid": True}, "name": "mkbound3"}]
    assert sum(line.startswith("mainlist/drawcylinder[5].mask: mask 1") for line in imported.dropped) == 1
    assert (out.parent / "Pier_mkbound2_0.stl").exists() and (out.parent / "Pier_mkbound3_1.stl").exists()
    kept = out.read_text()
    out.unlink()
    assert main(["import", str(path), "-o", str(out)]) == 2  # a surface is not replaced unasked
    assert "Pier_mkbound2_0.stl exists" in capsys.readouterr().err and not out.exists()
    out.write_text(kept)
    case = ts.load_case(str(out))
    particles = build_particles(case)
    pos = particles.pos
    lattice = np.stack(np.meshgrid(*[case.domain.min[a] + (np.arange(round((case.domain.max[a] - case.domain.min[a])
                                                                            / 0.02)) + 0.5) * 0.02
                                     for a in range(3)], indexing="ij"), -1).reshape(-1, 3)
    tolerance = 0.02 / 20

    def cylinder(p, grow):
        return (np.hypot(p[:, 0] - 0.8, p[:, 1] - 0.25) <= 0.08 + grow) & (p[:, 2] >= -grow) & (p[:, 2] <= 0.4 + grow)

    def sphere(p, grow):
        return np.linalg.norm(p - [1.05, 0.25, 0.2], axis=1) <= 0.07 + grow

    for body, inside in ((2, cylinder), (3, sphere)):
        mine = pos[particles.body == body]
        assert np.all(inside(mine, tolerance)), body
        deep = lattice[inside(lattice, -tolerance)]
        assert len(deep) > 0.9 * len(mine) and {tuple(p) for p in np.round(deep, 9)} <= {tuple(p) for p in np.round(mine, 9)}, body
