<?xml version="1.0" encoding="UTF-8" ?>
<!-- cases/wave_flume2d.yaml for DualSPHysics 5.4 (GenCase): the same flume, piston, damping zone,
     gauges and settings (Wendland, symplectic, CFL 0.2, coefsound 20, Fourtakas diffusion 0.1,
     laminar viscosity 1e-6 m^2/s with no turbulence model (ViscoTreatment 3), hswl 0.4 m), dp 0.02 m.
     Gauges: the free surface at one and two wavelengths (H_1L, H_2L) and the pair for the
     reflection (H_a, H_b). -->
<case>
    <casedef>
        <constantsdef>
            <gravity x="0" y="0" z="-9.81" />
            <rhop0 value="1000" />
            <rhopgradient value="2" />
            <hswl value="0.4" auto="false" />
            <gamma value="7" />
            <speedsystem value="0" auto="true" />
            <coefsound value="20" />
            <speedsound value="0" auto="true" />
            <coefh value="1.0" comment="h = coefh sqrt(dim) dp, as ours" />
            <cflnumber value="0.2" />
        </constantsdef>
        <mkconfig boundcount="240" fluidcount="9" />
        <geometry>
            <definition dp="0.02">
                <pointmin x="-0.35" y="0" z="-0.05" />
                <pointmax x="8.1" y="0" z="1.1" />
            </definition>
            <commands>
                <mainlist>
                    <!-- the lattice at odd multiples of dp/2, as ours: every box below (1 mm inside
                         the taichisph box, so that no lattice point lies on a face) holds the
                         lattice points taichisph makes for it; the fluid first, the solids over it -->
                    <setshapemode>dp | bound</setshapemode>
                    <setdrawmode mode="full" />
                    <setmkfluid mk="0" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="0.001" y="-1" z="0.001" />
                        <size x="7.998" y="2" z="0.398" />
                    </drawbox>
                    <setmkbound mk="0" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="-0.359" y="-1" z="-0.059" />
                        <size x="8.418" y="2" z="0.058" />
                    </drawbox>
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="-0.359" y="-1" z="0.001" />
                        <size x="0.058" y="2" z="0.798" />
                    </drawbox>
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="8.001" y="-1" z="0.001" />
                        <size x="0.058" y="2" z="0.798" />
                    </drawbox>
                    <setmkbound mk="10" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="-0.099" y="-1" z="0.001" />
                        <size x="0.098" y="2" z="0.698" />
                    </drawbox>
                    <shapeout file="" />
                </mainlist>
            </commands>
        </geometry>
        <motion>
            <objreal ref="10">
                <begin mov="1" start="0" />
                <mvnull id="1" />
            </objreal>
        </motion>
    </casedef>
    <execution>
        <special>
            <wavepaddles>
                <piston>
                    <mkbound value="10" />
                    <waveorder value="1" />
                    <start value="0" />
                    <duration value="0" />
                    <depth value="0.4" />
                    <pistondir x="1" y="0" z="0" />
                    <waveheight value="0.1" />
                    <waveperiod value="1.4" />
                    <phase value="0" />
                    <ramp value="2" />
                </piston>
            </wavepaddles>
            <damping>
                <dampingzone>
                    <limitmin x="5.6" y="0" z="0" />
                    <limitmax x="8.0" y="0" z="0" />
                    <overlimit value="1" />
                    <redumax value="10" />
                </dampingzone>
            </damping>
            <gauges>
                <default>
                    <computedt value="0.01" />
                    <output value="true" />
                    <outputdt value="0" />
                </default>
                <swl name="H_1L">
                    <masslimit coef="0.5" />
                    <pointdp coefdp="0.25" />
                    <point0 x="2.39" y="0" z="0" />
                    <point2 x="2.39" y="0" z="0.8" />
                </swl>
                <swl name="H_2L">
                    <masslimit coef="0.5" />
                    <pointdp coefdp="0.25" />
                    <point0 x="4.79" y="0" z="0" />
                    <point2 x="4.79" y="0" z="0.8" />
                </swl>
                <swl name="H_a">
                    <masslimit coef="0.5" />
                    <pointdp coefdp="0.25" />
                    <point0 x="2.0" y="0" z="0" />
                    <point2 x="2.0" y="0" z="0.8" />
                </swl>
                <swl name="H_b">
                    <masslimit coef="0.5" />
                    <pointdp coefdp="0.25" />
                    <point0 x="2.6" y="0" z="0" />
                    <point2 x="2.6" y="0" z="0.8" />
                </swl>
            </gauges>
        </special>
        <parameters>
            <parameter key="SavePosDouble" value="0" />
            <parameter key="StepAlgorithm" value="2" />
            <parameter key="Kernel" value="2" />
            <parameter key="ViscoTreatment" value="3" />
            <parameter key="Visco" value="0.000001" />
            <parameter key="ViscoBoundFactor" value="1" />
            <parameter key="DensityDT" value="2" />
            <parameter key="DensityDTvalue" value="0.1" />
            <parameter key="Shifting" value="0" />
            <parameter key="CoefDtMin" value="0.05" />
            <parameter key="DtIni" value="0" />
            <parameter key="DtMin" value="0" />
            <parameter key="TimeMax" value="12" />
            <parameter key="TimeOut" value="0.1" />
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
