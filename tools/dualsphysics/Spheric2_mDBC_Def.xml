<?xml version="1.0" encoding="UTF-8" ?>
<!-- cases/validation/spheric2_kleefsman.yaml for DualSPHysics 5.4 (GenCase) under its modified
     dynamic boundaries, dp 0.04 m: the same tank, column and box, and the bundled 3D settings
     (mDBC with free slip, SlipMode 3; artificial viscosity alpha 0.01; Fourtakas diffusion 0.1;
     Wendland, symplectic, CFL 0.2, coefsound 20, coefh 1), four wall layers outwards. GenCase
     computes each wall particle's normal from the list GeometryForNormals: the wall faces dp/2 in
     front of the boundary particles (the tank's interior box shrunk by dp/2, the box's particles'
     hull grown by dp/2). The box (x 0.6635-0.8245, y 0.295-0.698, z 0-0.161) is drawn by
     its particles' hull on the lattice, x 0.68-0.80, y 0.32-0.68, z 0-0.16: GenCase rounds a
     drawbox's corners to the nearest lattice point, and the box as measured gives a fifth column,
     at x 0.84, outside the faces. The tank's faces are drawn with their normals inverted (towards the
     water inside): GenCase gives a normal only to a particle behind a face, so without it the
     tank's particles away from its edges get none and stay dynamic boundaries (GenCase's log:
     "Final zero normals"; with it, only the particles beyond 2h, the fourth layer and the box's
     core, have none). pointmax leaves room for the far walls' four layers. Gauges: the water's
     surface at H1-H4 (swl) and the force on the box (GaugesForce_Fbox.csv). For another dp replace 0.04 in `dp`, `pointmin` (-6 dp), the
     box's hull and the GeometryForNormals sizes. `python tools/versus_dualsphysics.py spheric2` compares the runs. -->
<case>
    <casedef>
        <constantsdef>
            <gravity x="0" y="0" z="-9.81" />
            <rhop0 value="1000" />
            <rhopgradient value="2" />
            <hswl value="0" auto="true" />
            <gamma value="7" />
            <speedsystem value="0" auto="true" />
            <coefsound value="20" />
            <speedsound value="0" auto="true" />
            <coefh value="1.0" />
            <cflnumber value="0.2" />
        </constantsdef>
        <mkconfig boundcount="240" fluidcount="9"/>
        <geometry>
            <definition dp="0.04">
                <pointmin x="-0.24" y="-0.24" z="-0.24" />
                <pointmax x="3.5" y="1.3" z="1.2" />
            </definition>
            <commands>
                <list name="GeometryForNormals">
                    <setactive drawpoints="0" drawshapes="1"/>
                    <setshapemode>actual | bound</setshapemode>
                    <setmkbound mk="0" />
                    <setnormalinvert invert="true" />
                    <drawbox>
                        <boxfill>bottom | left | right | front | back</boxfill>
                        <point x="0.02" y="0.02" z="0.02" />
                        <size x="3.2" y="0.96" z="1" />
                    </drawbox>
                    <setmkbound mk="1" />
                    <setnormalinvert invert="false" />
                    <drawbox>
                        <boxfill>left | right | front | back | top</boxfill>
                        <point x="0.66" y="0.3" z="0.02" />
                        <size x="0.16" y="0.4" z="0.16" />
                    </drawbox>
                    <shapeout file="hdp" />
                    <resetdraw />
                </list>
                <mainlist>
                    <runlist name="GeometryForNormals" />
                    <setshapemode>dp | bound</setshapemode>
                    <setdrawmode mode="full" />
                    <setmkfluid mk="0" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="1.992" y="0" z="0" />
                        <size x="1.228" y="1.0" z="0.55" />
                    </drawbox>
                    <setmkbound mk="0" />
                    <drawbox>
                        <boxfill>bottom | left | right | front | back</boxfill>
                        <point x="0" y="0" z="0" />
                        <size x="3.22" y="1.0" z="1.0" />
                        <layers vdp="0,1,2,3" />
                    </drawbox>
                    <setmkbound mk="1" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="0.68" y="0.32" z="0" />
                        <size x="0.12" y="0.36" z="0.16" />
                    </drawbox>
                </mainlist>
            </commands>
        </geometry>
        <normals active="true">
            <norgeometry>
                <geometryfile file="[CaseName]_hdp_Actual.vtk" />
                <distanceh v="2" />
                <svshapes v="true" />
            </norgeometry>
        </normals>
    </casedef>
    <execution>
        <special>
            <gauges>
                <default>
                    <computedt value="0.005" />
                    <output value="true" />
                    <outputdt value="0" />
                </default>
                <swl name="H3_x1p488">
                    <masslimit coef="0.5" />
                    <pointdp coefdp="0.25" />
                    <point0 x="1.488" y="0.5" z="0" />
                    <point2 x="1.488" y="0.5" z="0.8" />
                </swl>
                <swl name="H2_x0p992">
                    <masslimit coef="0.5" />
                    <pointdp coefdp="0.25" />
                    <point0 x="0.992" y="0.5" z="0" />
                    <point2 x="0.992" y="0.5" z="0.8" />
                </swl>
                <swl name="H4_x2p638">
                    <masslimit coef="0.5" />
                    <pointdp coefdp="0.25" />
                    <point0 x="2.638" y="0.5" z="0" />
                    <point2 x="2.638" y="0.5" z="0.8" />
                </swl>
                <swl name="H1_x0p496">
                    <masslimit coef="0.5" />
                    <pointdp coefdp="0.25" />
                    <point0 x="0.496" y="0.5" z="0" />
                    <point2 x="0.496" y="0.5" z="0.8" />
                </swl>
                <force name="Fbox">
                    <target mkbound="1" />
                </force>
            </gauges>
        </special>
        <parameters>
            <parameter key="SavePosDouble" value="0" />
            <parameter key="Boundary" value="2" />
            <parameter key="SlipMode" value="3" />
            <parameter key="StepAlgorithm" value="2" />
            <parameter key="VerletSteps" value="40" />
            <parameter key="Kernel" value="2" />
            <parameter key="ViscoTreatment" value="1" />
            <parameter key="Visco" value="0.01" />
            <parameter key="ViscoBoundFactor" value="1" />
            <parameter key="DensityDT" value="2" />
            <parameter key="DensityDTvalue" value="0.1" />
            <parameter key="Shifting" value="0" />
            <parameter key="RigidAlgorithm" value="1" />
            <parameter key="CoefDtMin" value="0.05" />
            <parameter key="DtIni" value="0" />
            <parameter key="DtMin" value="0" />
            <parameter key="DtAllParticles" value="0" />
            <parameter key="TimeMax" value="1.1" />
            <parameter key="TimeOut" value="0.05" />
            <parameter key="PartsOutMax" value="1" />
            <parameter key="RhopOutMin" value="700" />
            <parameter key="RhopOutMax" value="1300" />
            <simulationdomain>
                <posmin x="default" y="default" z="default" />
                <posmax x="default" y="default" z="default + 50%" />
            </simulationdomain>
        </parameters>
    </execution>
</case>
