<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-14T02:23:37.433421+00:00 by Eclipse SUMO netconvert 1.28.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="roundabout.nod.xml"/>
        <edge-files value="roundabout.edg.xml"/>
    </input>

    <output>
        <output-file value="roundabout.net.xml"/>
    </output>

    <processing>
        <offset.disable-normalization value="true"/>
    </processing>

    <junctions>
        <no-turnarounds value="true"/>
    </junctions>

</netconvertConfiguration>
-->

<net version="1.20" junctionCornerDetail="5" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="0.00,0.00" convBoundary="0.00,0.00,200.00,200.00" origBoundary="0.00,0.00,200.00,200.00" projParameter="!"/>

    <edge id=":NE_0" function="internal">
        <lane id=":NE_0_0" index="0" speed="8.23" length="7.66" shape="123.31,107.44 121.18,107.78 119.38,108.47 117.91,109.50 116.77,110.87"/>
    </edge>
    <edge id=":NE_1" function="internal">
        <lane id=":NE_1_0" index="0" speed="8.33" length="8.40" shape="119.74,103.14 119.36,105.59 118.89,107.23 118.09,108.76 116.77,110.87"/>
    </edge>
    <edge id=":NN_0" function="internal">
        <lane id=":NN_0_0" index="0" speed="8.23" length="7.66" shape="92.56,123.31 92.22,121.18 91.53,119.38 90.50,117.91 89.13,116.77"/>
    </edge>
    <edge id=":NN_1" function="internal">
        <lane id=":NN_1_0" index="0" speed="8.33" length="8.40" shape="96.86,119.74 94.41,119.36 92.77,118.89 91.24,118.09 89.13,116.77"/>
    </edge>
    <edge id=":NS_0" function="internal">
        <lane id=":NS_0_0" index="0" speed="8.23" length="7.66" shape="107.44,76.69 107.78,78.82 108.47,80.62 109.50,82.09 110.87,83.23"/>
    </edge>
    <edge id=":NS_1" function="internal">
        <lane id=":NS_1_0" index="0" speed="8.33" length="8.40" shape="103.14,80.26 105.59,80.64 107.23,81.11 108.76,81.91 110.87,83.23"/>
    </edge>
    <edge id=":NW_0" function="internal">
        <lane id=":NW_0_0" index="0" speed="8.23" length="7.66" shape="76.69,92.56 78.82,92.22 80.62,91.53 82.09,90.50 83.23,89.13"/>
    </edge>
    <edge id=":NW_1" function="internal">
        <lane id=":NW_1_0" index="0" speed="8.33" length="8.40" shape="80.26,96.86 80.64,94.41 81.11,92.77 81.91,91.24 83.23,89.13"/>
    </edge>
    <edge id=":XE_0" function="internal">
        <lane id=":XE_0_0" index="0" speed="8.23" length="7.66" shape="116.77,89.13 117.91,90.50 119.38,91.53 121.18,92.22 123.31,92.56"/>
    </edge>
    <edge id=":XE_1" function="internal">
        <lane id=":XE_1_0" index="0" speed="8.33" length="8.40" shape="116.77,89.13 118.09,91.24 118.89,92.77 119.36,94.41 119.74,96.86"/>
    </edge>
    <edge id=":XN_0" function="internal">
        <lane id=":XN_0_0" index="0" speed="8.23" length="7.66" shape="110.87,116.77 109.50,117.91 108.47,119.38 107.78,121.18 107.44,123.31"/>
    </edge>
    <edge id=":XN_1" function="internal">
        <lane id=":XN_1_0" index="0" speed="8.33" length="8.40" shape="110.87,116.77 108.76,118.09 107.23,118.89 105.59,119.36 103.14,119.74"/>
    </edge>
    <edge id=":XS_0" function="internal">
        <lane id=":XS_0_0" index="0" speed="8.23" length="7.66" shape="89.13,83.23 90.50,82.09 91.53,80.62 92.22,78.82 92.56,76.69"/>
    </edge>
    <edge id=":XS_1" function="internal">
        <lane id=":XS_1_0" index="0" speed="8.33" length="8.40" shape="89.13,83.23 91.24,81.91 92.77,81.11 94.41,80.64 96.86,80.26"/>
    </edge>
    <edge id=":XW_0" function="internal">
        <lane id=":XW_0_0" index="0" speed="8.23" length="7.66" shape="83.23,110.87 82.09,109.50 80.62,108.47 78.82,107.78 76.69,107.44"/>
    </edge>
    <edge id=":XW_1" function="internal">
        <lane id=":XW_1_0" index="0" speed="8.33" length="8.40" shape="83.23,110.87 81.91,108.76 81.11,107.23 80.64,105.59 80.26,103.14"/>
    </edge>

    <edge id="E2R" from="E" to="NE" priority="1">
        <lane id="E2R_0" index="0" speed="13.89" length="77.03" shape="200.12,101.60 123.31,107.44"/>
    </edge>
    <edge id="N2R" from="N" to="NN" priority="1">
        <lane id="N2R_0" index="0" speed="13.89" length="77.03" shape="98.40,200.12 92.56,123.31"/>
    </edge>
    <edge id="R2E" from="XE" to="E" priority="1">
        <lane id="R2E_0" index="0" speed="13.89" length="77.03" shape="123.31,92.56 200.12,98.40"/>
    </edge>
    <edge id="R2N" from="XN" to="N" priority="1">
        <lane id="R2N_0" index="0" speed="13.89" length="77.03" shape="107.44,123.31 101.60,200.12"/>
    </edge>
    <edge id="R2S" from="XS" to="S" priority="1">
        <lane id="R2S_0" index="0" speed="13.89" length="77.03" shape="92.56,76.69 98.40,-0.12"/>
    </edge>
    <edge id="R2W" from="XW" to="W" priority="1">
        <lane id="R2W_0" index="0" speed="13.89" length="77.03" shape="76.69,107.44 -0.12,101.60"/>
    </edge>
    <edge id="R_NE_XN" from="NE" to="XN" priority="2" shape="117.29,106.29 116.68,107.78 115.93,109.20 115.07,110.55 114.10,111.83 113.01,113.01 111.83,114.10 110.55,115.07 109.20,115.93 107.78,116.68 106.29,117.29">
        <lane id="R_NE_XN_0" index="0" speed="8.33" length="8.41" shape="116.77,110.87 116.38,111.46 115.33,112.86 114.14,114.14 112.86,115.33 111.46,116.38 110.87,116.77"/>
    </edge>
    <edge id="R_NN_XW" from="NN" to="XW" priority="2" shape="93.71,117.29 92.22,116.68 90.80,115.93 89.45,115.07 88.17,114.10 86.99,113.01 85.90,111.83 84.93,110.55 84.07,109.20 83.32,107.78 82.71,106.29">
        <lane id="R_NN_XW_0" index="0" speed="8.33" length="8.41" shape="89.13,116.77 88.54,116.38 87.14,115.33 85.86,114.14 84.67,112.86 83.62,111.46 83.23,110.87"/>
    </edge>
    <edge id="R_NS_XE" from="NS" to="XE" priority="2" shape="106.29,82.71 107.78,83.32 109.20,84.07 110.55,84.93 111.83,85.90 113.01,86.99 114.10,88.17 115.07,89.45 115.93,90.80 116.68,92.22 117.29,93.71">
        <lane id="R_NS_XE_0" index="0" speed="8.33" length="8.41" shape="110.87,83.23 111.46,83.62 112.86,84.67 114.14,85.86 115.33,87.14 116.38,88.54 116.77,89.13"/>
    </edge>
    <edge id="R_NW_XS" from="NW" to="XS" priority="2" shape="82.71,93.71 83.32,92.22 84.07,90.80 84.93,89.45 85.90,88.17 86.99,86.99 88.17,85.90 89.45,84.93 90.80,84.07 92.22,83.32 93.71,82.71">
        <lane id="R_NW_XS_0" index="0" speed="8.33" length="8.41" shape="83.23,89.13 83.62,88.54 84.67,87.14 85.86,85.86 87.14,84.67 88.54,83.62 89.13,83.23"/>
    </edge>
    <edge id="R_XE_NE" from="XE" to="NE" priority="2" shape="117.29,93.71 117.77,95.24 118.12,96.80 118.33,98.40 118.40,100.00 118.33,101.60 118.12,103.20 117.77,104.76 117.29,106.29">
        <lane id="R_XE_NE_0" index="0" speed="8.33" length="6.31" shape="119.74,96.86 119.93,98.26 120.00,100.00 119.93,101.74 119.74,103.14"/>
    </edge>
    <edge id="R_XN_NN" from="XN" to="NN" priority="2" shape="106.29,117.29 104.76,117.77 103.20,118.12 101.60,118.33 100.00,118.40 98.40,118.33 96.80,118.12 95.24,117.77 93.71,117.29">
        <lane id="R_XN_NN_0" index="0" speed="8.33" length="6.31" shape="103.14,119.74 101.74,119.93 100.00,120.00 98.26,119.93 96.86,119.74"/>
    </edge>
    <edge id="R_XS_NS" from="XS" to="NS" priority="2" shape="93.71,82.71 95.24,82.23 96.80,81.88 98.40,81.67 100.00,81.60 101.60,81.67 103.20,81.88 104.76,82.23 106.29,82.71">
        <lane id="R_XS_NS_0" index="0" speed="8.33" length="6.31" shape="96.86,80.26 98.26,80.07 100.00,80.00 101.74,80.07 103.14,80.26"/>
    </edge>
    <edge id="R_XW_NW" from="XW" to="NW" priority="2" shape="82.71,106.29 82.23,104.76 81.88,103.20 81.67,101.60 81.60,100.00 81.67,98.40 81.88,96.80 82.23,95.24 82.71,93.71">
        <lane id="R_XW_NW_0" index="0" speed="8.33" length="6.31" shape="80.26,103.14 80.07,101.74 80.00,100.00 80.07,98.26 80.26,96.86"/>
    </edge>
    <edge id="S2R" from="S" to="NS" priority="1">
        <lane id="S2R_0" index="0" speed="13.89" length="77.03" shape="101.60,-0.12 107.44,76.69"/>
    </edge>
    <edge id="W2R" from="W" to="NW" priority="1">
        <lane id="W2R_0" index="0" speed="13.89" length="77.03" shape="-0.12,98.40 76.69,92.56"/>
    </edge>

    <junction id="E" type="dead_end" x="200.00" y="100.00" incLanes="R2E_0" intLanes="" shape="200.00,100.00 200.24,103.19 200.24,96.81"/>
    <junction id="N" type="dead_end" x="100.00" y="200.00" incLanes="R2N_0" intLanes="" shape="100.00,200.00 96.81,200.24 103.19,200.24"/>
    <junction id="NE" type="priority" x="117.29" y="106.29" incLanes="E2R_0 R_XE_NE_0" intLanes=":NE_0_0 :NE_1_0" shape="123.43,109.03 123.19,105.84 122.00,105.67 121.61,105.37 121.36,104.93 121.26,104.35 121.29,103.63 118.19,102.66 117.68,105.66 117.35,106.68 116.88,107.65 116.20,108.77 115.26,110.25 118.27,111.48 119.46,110.25 120.25,109.79 121.18,109.43 122.24,109.18">
        <request index="0" response="10" foes="10" cont="0"/>
        <request index="1" response="00" foes="01" cont="0"/>
    </junction>
    <junction id="NN" type="priority" x="93.71" y="117.29" incLanes="N2R_0 R_XN_NN_0" intLanes=":NN_0_0 :NN_1_0" shape="90.97,123.43 94.16,123.19 94.33,122.00 94.63,121.61 95.07,121.36 95.65,121.26 96.37,121.29 97.34,118.19 94.34,117.68 93.32,117.35 92.35,116.88 91.23,116.20 89.75,115.26 88.52,118.27 89.75,119.46 90.21,120.25 90.57,121.18 90.82,122.24">
        <request index="0" response="10" foes="10" cont="0"/>
        <request index="1" response="00" foes="01" cont="0"/>
    </junction>
    <junction id="NS" type="priority" x="106.29" y="82.71" incLanes="S2R_0 R_XS_NS_0" intLanes=":NS_0_0 :NS_1_0" shape="110.25,84.74 111.48,81.73 110.25,80.54 109.79,79.75 109.43,78.82 109.18,77.76 109.03,76.57 105.84,76.81 105.67,78.00 105.37,78.39 104.93,78.64 104.35,78.74 103.63,78.71 102.66,81.81 105.66,82.32 106.68,82.65 107.65,83.12 108.77,83.80">
        <request index="0" response="10" foes="10" cont="0"/>
        <request index="1" response="00" foes="01" cont="0"/>
    </junction>
    <junction id="NW" type="priority" x="82.71" y="93.71" incLanes="W2R_0 R_XW_NW_0" intLanes=":NW_0_0 :NW_1_0" shape="84.74,89.75 81.73,88.52 80.54,89.75 79.75,90.21 78.82,90.57 77.76,90.82 76.57,90.97 76.81,94.16 78.00,94.33 78.39,94.63 78.64,95.07 78.74,95.65 78.71,96.37 81.81,97.34 82.32,94.34 82.65,93.32 83.12,92.35 83.80,91.23">
        <request index="0" response="10" foes="10" cont="0"/>
        <request index="1" response="00" foes="01" cont="0"/>
    </junction>
    <junction id="S" type="dead_end" x="100.00" y="0.00" incLanes="R2S_0" intLanes="" shape="100.00,0.00 103.19,-0.24 96.81,-0.24"/>
    <junction id="W" type="dead_end" x="0.00" y="100.00" incLanes="R2W_0" intLanes="" shape="0.00,100.00 -0.24,96.81 -0.24,103.19"/>
    <junction id="XE" type="priority" x="117.29" y="93.71" incLanes="R_NS_XE_0" intLanes=":XE_0_0 :XE_1_0" shape="118.19,97.34 121.29,96.37 121.36,95.07 121.61,94.63 122.00,94.33 122.52,94.17 123.19,94.16 123.43,90.97 121.18,90.57 120.25,90.21 119.46,89.75 118.80,89.19 118.27,88.52 115.26,89.75 116.88,92.35 117.35,93.32 117.68,94.34 117.94,95.62">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="XN" type="priority" x="106.29" y="117.29" incLanes="R_NE_XN_0" intLanes=":XN_0_0 :XN_1_0" shape="111.48,118.27 110.25,115.26 107.65,116.88 106.68,117.35 105.66,117.68 104.38,117.94 102.66,118.19 103.63,121.29 104.93,121.36 105.37,121.61 105.67,122.00 105.83,122.52 105.84,123.19 109.03,123.43 109.43,121.18 109.79,120.25 110.25,119.46 110.81,118.80">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="XS" type="priority" x="93.71" y="82.71" incLanes="R_NW_XS_0" intLanes=":XS_0_0 :XS_1_0" shape="97.34,81.81 96.37,78.71 95.07,78.64 94.63,78.39 94.33,78.00 94.17,77.48 94.16,76.81 90.97,76.57 90.57,78.82 90.21,79.75 89.75,80.54 89.19,81.20 88.52,81.73 89.75,84.74 92.35,83.12 93.32,82.65 94.34,82.32 95.62,82.06">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="XW" type="priority" x="82.71" y="106.29" incLanes="R_NN_XW_0" intLanes=":XW_0_0 :XW_1_0" shape="81.73,111.48 84.74,110.25 83.12,107.65 82.65,106.68 82.32,105.66 82.06,104.38 81.81,102.66 78.71,103.63 78.64,104.93 78.39,105.37 78.00,105.67 77.48,105.83 76.81,105.84 76.57,109.03 78.82,109.43 79.75,109.79 80.54,110.25 81.20,110.81">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>

    <connection from="E2R" to="R_NE_XN" fromLane="0" toLane="0" via=":NE_0_0" dir="r" state="m" visibility="9.00"/>
    <connection from="N2R" to="R_NN_XW" fromLane="0" toLane="0" via=":NN_0_0" dir="r" state="m" visibility="9.00"/>
    <connection from="R_NE_XN" to="R2N" fromLane="0" toLane="0" via=":XN_0_0" dir="r" state="M"/>
    <connection from="R_NE_XN" to="R_XN_NN" fromLane="0" toLane="0" via=":XN_1_0" dir="s" state="M"/>
    <connection from="R_NN_XW" to="R2W" fromLane="0" toLane="0" via=":XW_0_0" dir="r" state="M"/>
    <connection from="R_NN_XW" to="R_XW_NW" fromLane="0" toLane="0" via=":XW_1_0" dir="s" state="M"/>
    <connection from="R_NS_XE" to="R2E" fromLane="0" toLane="0" via=":XE_0_0" dir="r" state="M"/>
    <connection from="R_NS_XE" to="R_XE_NE" fromLane="0" toLane="0" via=":XE_1_0" dir="s" state="M"/>
    <connection from="R_NW_XS" to="R2S" fromLane="0" toLane="0" via=":XS_0_0" dir="r" state="M"/>
    <connection from="R_NW_XS" to="R_XS_NS" fromLane="0" toLane="0" via=":XS_1_0" dir="s" state="M"/>
    <connection from="R_XE_NE" to="R_NE_XN" fromLane="0" toLane="0" via=":NE_1_0" dir="s" state="M"/>
    <connection from="R_XN_NN" to="R_NN_XW" fromLane="0" toLane="0" via=":NN_1_0" dir="s" state="M"/>
    <connection from="R_XS_NS" to="R_NS_XE" fromLane="0" toLane="0" via=":NS_1_0" dir="s" state="M"/>
    <connection from="R_XW_NW" to="R_NW_XS" fromLane="0" toLane="0" via=":NW_1_0" dir="s" state="M"/>
    <connection from="S2R" to="R_NS_XE" fromLane="0" toLane="0" via=":NS_0_0" dir="r" state="m" visibility="9.00"/>
    <connection from="W2R" to="R_NW_XS" fromLane="0" toLane="0" via=":NW_0_0" dir="r" state="m" visibility="9.00"/>

    <connection from=":NE_0" to="R_NE_XN" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":NE_1" to="R_NE_XN" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":NN_0" to="R_NN_XW" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":NN_1" to="R_NN_XW" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":NS_0" to="R_NS_XE" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":NS_1" to="R_NS_XE" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":NW_0" to="R_NW_XS" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":NW_1" to="R_NW_XS" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":XE_0" to="R2E" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":XE_1" to="R_XE_NE" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":XN_0" to="R2N" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":XN_1" to="R_XN_NN" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":XS_0" to="R2S" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":XS_1" to="R_XS_NS" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":XW_0" to="R2W" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":XW_1" to="R_XW_NW" fromLane="0" toLane="0" dir="s" state="M"/>

    <roundabout nodes="NE NN NS NW XE XN XS XW" edges="R_NE_XN R_NN_XW R_NS_XE R_NW_XS R_XE_NE R_XN_NN R_XS_NS R_XW_NW"/>

</net>
