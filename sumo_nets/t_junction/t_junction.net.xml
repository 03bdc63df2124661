<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-14T02:21:34.550903+00:00 by Eclipse SUMO netconvert 1.28.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="t_junction.nod.xml"/>
        <edge-files value="t_junction.edg.xml"/>
        <connection-files value="t_junction.con.xml"/>
    </input>

    <output>
        <output-file value="t_junction.net.xml"/>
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

    <location netOffset="0.00,0.00" convBoundary="0.00,0.00,160.00,83.20" origBoundary="0.00,0.00,160.00,83.20" projParameter="!"/>

    <edge id=":C_0" function="internal">
        <lane id=":C_0_0" index="0" speed="13.89" length="14.40" shape="87.20,84.80 72.80,84.80"/>
    </edge>
    <edge id=":C_1" function="internal">
        <lane id=":C_1_0" index="0" speed="8.00" length="4.07" shape="87.20,81.60 83.35,81.05 83.20,80.96"/>
    </edge>
    <edge id=":C_6" function="internal">
        <lane id=":C_6_0" index="0" speed="8.00" length="10.13" shape="83.20,80.96 80.60,79.40 78.95,76.65 78.40,72.80"/>
    </edge>
    <edge id=":C_2" function="internal">
        <lane id=":C_2_0" index="0" speed="6.51" length="9.03" shape="81.60,72.80 81.95,75.25 83.00,77.00 84.75,78.05 87.20,78.40"/>
    </edge>
    <edge id=":C_3" function="internal">
        <lane id=":C_3_0" index="0" speed="8.67" length="16.85" shape="81.60,72.80 81.05,78.05 79.40,81.80 76.65,84.05 72.80,84.80"/>
    </edge>
    <edge id=":C_4" function="internal">
        <lane id=":C_4_0" index="0" speed="6.51" length="9.03" shape="72.80,78.40 75.25,78.05 77.00,77.00 78.05,75.25 78.40,72.80"/>
    </edge>
    <edge id=":C_5" function="internal">
        <lane id=":C_5_0" index="0" speed="13.89" length="14.40" shape="72.80,78.40 87.20,78.40"/>
    </edge>
    <edge id=":M_0" function="internal">
        <lane id=":M_0_0" index="0" speed="13.89" length="8.00" shape="124.00,84.80 116.00,84.80"/>
    </edge>

    <edge id="C2E" from="C" to="E" priority="2">
        <lane id="C2E_0" index="0" speed="13.89" length="72.80" shape="87.20,78.40 160.00,78.40"/>
    </edge>
    <edge id="C2S" from="C" to="S" priority="1">
        <lane id="C2S_0" index="0" speed="11.11" length="72.80" shape="78.40,72.80 78.40,0.00"/>
    </edge>
    <edge id="C2W" from="C" to="W" priority="2" shape="80.00,83.20 0.00,83.20">
        <lane id="C2W_0" index="0" speed="13.89" length="72.80" shape="72.80,84.80 0.00,84.80"/>
    </edge>
    <edge id="E2M" from="E" to="M" priority="2" shape="160.00,83.20 120.00,83.20">
        <lane id="E2M_0" index="0" speed="13.89" length="36.00" shape="160.00,84.80 124.00,84.80"/>
    </edge>
    <edge id="M2C" from="M" to="C" priority="2">
        <lane id="M2C_0" index="0" speed="13.89" length="28.80" shape="116.00,84.80 87.20,84.80"/>
        <lane id="M2C_1" index="1" speed="13.89" length="28.80" shape="116.00,81.60 87.20,81.60"/>
    </edge>
    <edge id="S2C" from="S" to="C" priority="1">
        <lane id="S2C_0" index="0" speed="11.11" length="72.80" shape="81.60,0.00 81.60,72.80"/>
    </edge>
    <edge id="W2C" from="W" to="C" priority="2">
        <lane id="W2C_0" index="0" speed="13.89" length="72.80" shape="0.00,78.40 72.80,78.40"/>
    </edge>

    <junction id="C" type="priority" x="80.00" y="80.00" incLanes="M2C_0 M2C_1 S2C_0 W2C_0" intLanes=":C_0_0 :C_6_0 :C_2_0 :C_3_0 :C_4_0 :C_5_0" shape="87.20,86.40 87.20,76.80 84.98,76.36 84.20,75.80 83.64,75.02 83.31,74.02 83.20,72.80 76.80,72.80 76.36,75.02 75.80,75.80 75.02,76.36 74.02,76.69 72.80,76.80 72.80,86.40">
        <request index="0" response="000000" foes="001000" cont="0"/>
        <request index="1" response="110000" foes="111000" cont="1"/>
        <request index="2" response="100000" foes="100000" cont="0"/>
        <request index="3" response="100011" foes="100011" cont="0"/>
        <request index="4" response="000000" foes="000010" cont="0"/>
        <request index="5" response="000000" foes="001110" cont="0"/>
    </junction>
    <junction id="E" type="dead_end" x="160.00" y="80.00" incLanes="C2E_0" intLanes="" shape="160.00,83.20 160.00,76.80 160.00,80.00"/>
    <junction id="M" type="priority" x="120.00" y="80.00" incLanes="E2M_0" intLanes=":M_0_0" shape="124.00,86.40 124.00,83.20 120.97,82.37 119.03,80.83 117.79,80.24 116.00,80.00 116.00,86.40">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="S" type="dead_end" x="80.00" y="0.00" incLanes="C2S_0" intLanes="" shape="80.00,0.00 76.80,0.00 80.00,0.00"/>
    <junction id="W" type="dead_end" x="0.00" y="80.00" incLanes="C2W_0" intLanes="" shape="0.00,80.00 0.00,86.40 0.00,83.20"/>

    <junction id=":C_6_0" type="internal" x="83.20" y="80.96" incLanes=":C_1_0 W2C_0" intLanes=":C_3_0 :C_4_0 :C_5_0"/>

    <connection from="E2M" to="M2C" fromLane="0" toLane="0" via=":M_0_0" dir="s" state="M"/>
    <connection from="M2C" to="C2W" fromLane="0" toLane="0" via=":C_0_0" dir="s" state="M"/>
    <connection from="M2C" to="C2S" fromLane="1" toLane="0" via=":C_1_0" dir="l" state="m"/>
    <connection from="S2C" to="C2E" fromLane="0" toLane="0" via=":C_2_0" dir="r" state="m"/>
    <connection from="S2C" to="C2W" fromLane="0" toLane="0" via=":C_3_0" dir="l" state="m"/>
    <connection from="W2C" to="C2S" fromLane="0" toLane="0" via=":C_4_0" dir="r" state="M"/>
    <connection from="W2C" to="C2E" fromLane="0" toLane="0" via=":C_5_0" dir="s" state="M"/>

    <connection from=":C_0" to="C2W" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_1" to="C2S" fromLane="0" toLane="0" via=":C_6_0" dir="l" state="m"/>
    <connection from=":C_6" to="C2S" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C_2" to="C2E" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_3" to="C2W" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C_4" to="C2S" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_5" to="C2E" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":M_0" to="M2C" fromLane="0" toLane="0" dir="s" state="M"/>

</net>
