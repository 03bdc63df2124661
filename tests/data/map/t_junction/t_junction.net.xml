<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-14T02:20:10.264460+00:00 by Eclipse SUMO netconvert 1.28.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="t_junction.nod.xml"/>
        <edge-files value="t_junction.edg.xml"/>
        <connection-files value="t_junction.con.xml"/>
    </input>

    <output>
        <output-file value="t_junction.net.xml"/>
    </output>

    <junctions>
        <no-turnarounds value="true"/>
    </junctions>

    <report>
        <no-warnings value="true"/>
    </report>

</netconvertConfiguration>
-->

<net version="1.20" junctionCornerDetail="5" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="100.00,100.00" convBoundary="0.00,0.00,200.00,103.20" origBoundary="-100.00,-100.00,100.00,0.00" projParameter="!"/>

    <edge id=":C_0" function="internal">
        <lane id=":C_0_0" index="0" speed="13.89" length="14.83" shape="107.20,104.80 102.54,104.30 99.11,103.20 96.12,102.10 92.80,101.60"/>
    </edge>
    <edge id=":C_1" function="internal">
        <lane id=":C_1_0" index="0" speed="8.00" length="4.07" shape="107.20,101.60 103.35,101.05 103.20,100.96"/>
    </edge>
    <edge id=":C_6" function="internal">
        <lane id=":C_6_0" index="0" speed="8.00" length="10.13" shape="103.20,100.96 100.60,99.40 98.95,96.65 98.40,92.80"/>
    </edge>
    <edge id=":C_2" function="internal">
        <lane id=":C_2_0" index="0" speed="6.51" length="9.03" shape="101.60,92.80 101.95,95.25 103.00,97.00 104.75,98.05 107.20,98.40"/>
    </edge>
    <edge id=":C_3" function="internal">
        <lane id=":C_3_0" index="0" speed="8.00" length="14.19" shape="101.60,92.80 101.05,96.65 99.40,99.40 96.65,101.05 92.80,101.60"/>
    </edge>
    <edge id=":C_4" function="internal">
        <lane id=":C_4_0" index="0" speed="6.51" length="9.03" shape="92.80,98.40 95.25,98.05 97.00,97.00 98.05,95.25 98.40,92.80"/>
    </edge>
    <edge id=":C_5" function="internal">
        <lane id=":C_5_0" index="0" speed="13.89" length="14.40" shape="92.80,98.40 107.20,98.40"/>
    </edge>
    <edge id=":E2C.-30_0" function="internal">
        <lane id=":E2C.-30_0_0" index="0" speed="13.89" length="8.40" shape="134.00,104.80 126.00,104.80"/>
        <lane id=":E2C.-30_0_1" index="1" speed="13.89" length="8.40" shape="134.00,104.80 131.54,104.30 130.00,103.20 128.46,102.10 126.00,101.60"/>
    </edge>

    <edge id="C2E" from="C" to="E" priority="3">
        <lane id="C2E_0" index="0" speed="13.89" length="92.80" shape="107.20,98.40 200.00,98.40"/>
    </edge>
    <edge id="C2S" from="C" to="S" priority="1">
        <lane id="C2S_0" index="0" speed="11.11" length="92.80" shape="98.40,92.80 98.40,0.00"/>
    </edge>
    <edge id="C2W" from="C" to="W" priority="3">
        <lane id="C2W_0" index="0" speed="13.89" length="92.80" shape="92.80,101.60 0.00,101.60"/>
    </edge>
    <edge id="E2C" from="E" to="E2C.-30" priority="3" shape="200.00,103.20 130.00,103.20">
        <lane id="E2C_0" index="0" speed="13.89" length="66.00" shape="200.00,104.80 134.00,104.80"/>
    </edge>
    <edge id="E2C.-30" from="E2C.-30" to="C" priority="3">
        <lane id="E2C.-30_0" index="0" speed="13.89" length="18.80" shape="126.00,104.80 107.20,104.80"/>
        <lane id="E2C.-30_1" index="1" speed="13.89" length="18.80" shape="126.00,101.60 107.20,101.60"/>
    </edge>
    <edge id="S2C" from="S" to="C" priority="1">
        <lane id="S2C_0" index="0" speed="11.11" length="92.80" shape="101.60,0.00 101.60,92.80"/>
    </edge>
    <edge id="W2C" from="W" to="C" priority="3">
        <lane id="W2C_0" index="0" speed="13.89" length="92.80" shape="0.00,98.40 92.80,98.40"/>
    </edge>

    <junction id="C" type="priority" x="100.00" y="100.00" incLanes="E2C.-30_0 E2C.-30_1 S2C_0 W2C_0" intLanes=":C_0_0 :C_6_0 :C_2_0 :C_3_0 :C_4_0 :C_5_0" shape="107.20,106.40 107.20,96.80 104.98,96.36 104.20,95.80 103.64,95.02 103.31,94.02 103.20,92.80 96.80,92.80 96.36,95.02 95.80,95.80 95.02,96.36 94.02,96.69 92.80,96.80 92.80,103.20 95.92,103.44 98.17,104.03 101.83,105.57 104.08,106.16">
        <request index="0" response="000000" foes="001000" cont="0"/>
        <request index="1" response="110000" foes="111000" cont="1"/>
        <request index="2" response="100000" foes="100000" cont="0"/>
        <request index="3" response="100011" foes="100011" cont="0"/>
        <request index="4" response="000000" foes="000010" cont="0"/>
        <request index="5" response="000000" foes="001110" cont="0"/>
    </junction>
    <junction id="E" type="dead_end" x="200.00" y="100.00" incLanes="C2E_0" intLanes="" shape="200.00,103.20 200.00,96.80 200.00,100.00"/>
    <junction id="E2C.-30" type="priority" x="130.00" y="100.00" incLanes="E2C_0" intLanes=":E2C.-30_0_0 :E2C.-30_0_1" shape="134.00,106.40 134.00,103.20 130.97,102.37 129.03,100.83 127.79,100.24 126.00,100.00 126.00,106.40">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="S" type="dead_end" x="100.00" y="0.00" incLanes="C2S_0" intLanes="" shape="100.00,0.00 96.80,0.00 100.00,0.00"/>
    <junction id="W" type="dead_end" x="0.00" y="100.00" incLanes="C2W_0" intLanes="" shape="0.00,100.00 0.00,103.20 0.00,100.00"/>

    <junction id=":C_6_0" type="internal" x="103.20" y="100.96" incLanes=":C_1_0 W2C_0" intLanes=":C_3_0 :C_4_0 :C_5_0"/>

    <connection from="E2C" to="E2C.-30" fromLane="0" toLane="0" via=":E2C.-30_0_0" dir="s" state="M"/>
    <connection from="E2C" to="E2C.-30" fromLane="0" toLane="1" via=":E2C.-30_0_1" dir="s" state="M"/>
    <connection from="E2C.-30" to="C2W" fromLane="0" toLane="0" via=":C_0_0" dir="s" state="M"/>
    <connection from="E2C.-30" to="C2S" fromLane="1" toLane="0" via=":C_1_0" dir="l" state="m"/>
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
    <connection from=":E2C.-30_0" to="E2C.-30" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":E2C.-30_0" to="E2C.-30" fromLane="1" toLane="1" dir="s" state="M"/>

</net>
