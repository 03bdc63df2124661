<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-14T02:23:37.229942+00:00 by Eclipse SUMO netconvert 1.28.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="crossroad_unmarked.nod.xml"/>
        <edge-files value="crossroad_unmarked.edg.xml"/>
    </input>

    <output>
        <output-file value="crossroad_unmarked.net.xml"/>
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

    <location netOffset="0.00,0.00" convBoundary="0.00,0.00,140.00,140.00" origBoundary="0.00,0.00,140.00,140.00" projParameter="!"/>

    <edge id=":C_0" function="internal">
        <lane id=":C_0_0" index="0" speed="7.23" length="10.14" shape="69.50,77.84 68.75,75.11 67.38,73.16 65.40,71.99 62.80,71.60"/>
    </edge>
    <edge id=":C_1" function="internal">
        <lane id=":C_1_0" index="0" speed="8.33" length="15.09" shape="69.50,77.84 69.03,74.10 68.69,70.34 68.47,66.56 68.40,62.80"/>
    </edge>
    <edge id=":C_2" function="internal">
        <lane id=":C_2_0" index="0" speed="7.77" length="14.76" shape="69.50,77.84 69.51,73.71 70.88,70.76 73.60,68.99 77.69,68.40"/>
    </edge>
    <edge id=":C_3" function="internal">
        <lane id=":C_3_0" index="0" speed="6.22" length="9.05" shape="77.69,71.60 75.18,71.96 73.51,73.05 72.68,74.85 72.67,77.39"/>
    </edge>
    <edge id=":C_4" function="internal">
        <lane id=":C_4_0" index="0" speed="8.33" length="14.89" shape="77.69,71.60 62.80,71.60"/>
    </edge>
    <edge id=":C_5" function="internal">
        <lane id=":C_5_0" index="0" speed="8.11" length="14.59" shape="77.69,71.60 73.63,71.05 70.72,69.40 68.98,66.65 68.40,62.80"/>
    </edge>
    <edge id=":C_6" function="internal">
        <lane id=":C_6_0" index="0" speed="6.63" length="9.43" shape="71.60,62.80 71.98,65.25 73.12,67.00 75.03,68.05 77.69,68.40"/>
    </edge>
    <edge id=":C_7" function="internal">
        <lane id=":C_7_0" index="0" speed="8.33" length="14.64" shape="71.60,62.80 71.67,66.49 71.87,70.11 72.21,73.72 72.67,77.39"/>
    </edge>
    <edge id=":C_8" function="internal">
        <lane id=":C_8_0" index="0" speed="8.00" length="14.19" shape="71.60,62.80 71.05,66.65 69.40,69.40 66.65,71.05 62.80,71.60"/>
    </edge>
    <edge id=":C_9" function="internal">
        <lane id=":C_9_0" index="0" speed="6.51" length="9.03" shape="62.80,68.40 65.25,68.05 67.00,67.00 68.05,65.25 68.40,62.80"/>
    </edge>
    <edge id=":C_10" function="internal">
        <lane id=":C_10_0" index="0" speed="8.33" length="14.89" shape="62.80,68.40 77.69,68.40"/>
    </edge>
    <edge id=":C_11" function="internal">
        <lane id=":C_11_0" index="0" speed="8.33" length="14.79" shape="62.80,68.40 66.64,68.96 69.56,70.65 71.57,73.45 72.67,77.39"/>
    </edge>

    <edge id="C2E" from="C" to="E" priority="1">
        <lane id="C2E_0" index="0" speed="8.33" length="62.31" shape="77.69,68.40 140.00,68.40"/>
    </edge>
    <edge id="C2N" from="C" to="N" priority="1">
        <lane id="C2N_0" index="0" speed="8.33" length="63.02" shape="72.67,77.39 81.58,139.77"/>
    </edge>
    <edge id="C2S" from="C" to="S" priority="1">
        <lane id="C2S_0" index="0" speed="8.33" length="62.80" shape="68.40,62.80 68.40,0.00"/>
    </edge>
    <edge id="C2W" from="C" to="W" priority="1">
        <lane id="C2W_0" index="0" speed="8.33" length="62.80" shape="62.80,71.60 0.00,71.60"/>
    </edge>
    <edge id="E2C" from="E" to="C" priority="1">
        <lane id="E2C_0" index="0" speed="8.33" length="62.31" shape="140.00,71.60 77.69,71.60"/>
    </edge>
    <edge id="N2C" from="N" to="C" priority="1">
        <lane id="N2C_0" index="0" speed="8.33" length="63.02" shape="78.42,140.23 69.50,77.84"/>
    </edge>
    <edge id="S2C" from="S" to="C" priority="1">
        <lane id="S2C_0" index="0" speed="8.33" length="62.80" shape="71.60,0.00 71.60,62.80"/>
    </edge>
    <edge id="W2C" from="W" to="C" priority="1">
        <lane id="W2C_0" index="0" speed="8.33" length="62.80" shape="0.00,68.40 62.80,68.40"/>
    </edge>

    <junction id="C" type="right_before_left" x="70.00" y="70.00" incLanes="N2C_0 E2C_0 S2C_0 W2C_0" intLanes=":C_0_0 :C_1_0 :C_2_0 :C_3_0 :C_4_0 :C_5_0 :C_6_0 :C_7_0 :C_8_0 :C_9_0 :C_10_0 :C_11_0" shape="67.92,78.06 74.26,77.16 74.39,74.96 74.83,74.19 75.53,73.64 76.48,73.31 77.69,73.20 77.69,66.80 75.20,66.36 74.32,65.80 73.70,65.02 73.32,64.02 73.20,62.80 66.80,62.80 66.36,65.02 65.80,65.80 65.02,66.36 64.02,66.69 62.80,66.80 62.80,73.20 65.34,73.74 66.29,74.42 67.04,75.36 67.58,76.58">
        <request index="0"  response="000000000000" foes="000100010000" cont="0"/>
        <request index="1"  response="111000000000" foes="111100110000" cont="0"/>
        <request index="2"  response="110111000000" foes="110111110000" cont="0"/>
        <request index="3"  response="000000000000" foes="100010000000" cont="0"/>
        <request index="4"  response="000000000111" foes="100110000111" cont="0"/>
        <request index="5"  response="111000000110" foes="111110000110" cont="0"/>
        <request index="6"  response="000000000000" foes="010000000100" cont="0"/>
        <request index="7"  response="000000111000" foes="110000111100" cont="0"/>
        <request index="8"  response="000000110011" foes="110000110111" cont="0"/>
        <request index="9"  response="000000000000" foes="000000100010" cont="0"/>
        <request index="10" response="000111000000" foes="000111100110" cont="0"/>
        <request index="11" response="000110011000" foes="000110111110" cont="0"/>
    </junction>
    <junction id="E" type="dead_end" x="140.00" y="70.00" incLanes="C2E_0" intLanes="" shape="140.00,70.00 140.00,66.80 140.00,70.00"/>
    <junction id="N" type="dead_end" x="80.00" y="140.00" incLanes="C2N_0" intLanes="" shape="80.00,140.00 83.17,139.55 80.00,140.00"/>
    <junction id="S" type="dead_end" x="70.00" y="0.00" incLanes="C2S_0" intLanes="" shape="70.00,0.00 66.80,0.00 70.00,0.00"/>
    <junction id="W" type="dead_end" x="0.00" y="70.00" incLanes="C2W_0" intLanes="" shape="0.00,70.00 0.00,73.20 0.00,70.00"/>

    <connection from="E2C" to="C2N" fromLane="0" toLane="0" via=":C_3_0" dir="r" state="M"/>
    <connection from="E2C" to="C2W" fromLane="0" toLane="0" via=":C_4_0" dir="s" state="="/>
    <connection from="E2C" to="C2S" fromLane="0" toLane="0" via=":C_5_0" dir="l" state="="/>
    <connection from="N2C" to="C2W" fromLane="0" toLane="0" via=":C_0_0" dir="r" state="M"/>
    <connection from="N2C" to="C2S" fromLane="0" toLane="0" via=":C_1_0" dir="s" state="="/>
    <connection from="N2C" to="C2E" fromLane="0" toLane="0" via=":C_2_0" dir="l" state="="/>
    <connection from="S2C" to="C2E" fromLane="0" toLane="0" via=":C_6_0" dir="r" state="M"/>
    <connection from="S2C" to="C2N" fromLane="0" toLane="0" via=":C_7_0" dir="s" state="="/>
    <connection from="S2C" to="C2W" fromLane="0" toLane="0" via=":C_8_0" dir="l" state="="/>
    <connection from="W2C" to="C2S" fromLane="0" toLane="0" via=":C_9_0" dir="r" state="M"/>
    <connection from="W2C" to="C2E" fromLane="0" toLane="0" via=":C_10_0" dir="s" state="="/>
    <connection from="W2C" to="C2N" fromLane="0" toLane="0" via=":C_11_0" dir="l" state="="/>

    <connection from=":C_0" to="C2W" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_1" to="C2S" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_2" to="C2E" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C_3" to="C2N" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_4" to="C2W" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_5" to="C2S" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C_6" to="C2E" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_7" to="C2N" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_8" to="C2W" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C_9" to="C2S" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_10" to="C2E" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_11" to="C2N" fromLane="0" toLane="0" dir="l" state="M"/>

</net>
