<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-14T02:20:27.242794+00:00 by Eclipse SUMO netconvert 1.28.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="tjunction.nod.xml"/>
        <edge-files value="tjunction.edg.xml"/>
        <connection-files value="tjunction.con.xml"/>
    </input>

    <output>
        <output-file value="tjunction.net.xml"/>
    </output>

    <junctions>
        <no-turnarounds value="true"/>
    </junctions>

</netconvertConfiguration>
-->

<net version="1.20" junctionCornerDetail="5" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="150.00,150.00" convBoundary="0.00,0.00,300.00,150.00" origBoundary="-150.00,-150.00,150.00,0.00" projParameter="!"/>

    <edge id=":C_0" function="internal">
        <lane id=":C_0_0" index="0" speed="13.89" length="14.40" shape="157.20,151.60 142.80,151.60"/>
    </edge>
    <edge id=":C_1" function="internal">
        <lane id=":C_1_0" index="0" speed="8.00" length="4.07" shape="157.20,151.60 153.35,151.05 153.20,150.96"/>
    </edge>
    <edge id=":C_6" function="internal">
        <lane id=":C_6_0" index="0" speed="8.00" length="10.13" shape="153.20,150.96 150.60,149.40 148.95,146.65 148.40,142.80"/>
    </edge>
    <edge id=":C_2" function="internal">
        <lane id=":C_2_0" index="0" speed="6.51" length="9.03" shape="151.60,142.80 151.95,145.25 153.00,147.00 154.75,148.05 157.20,148.40"/>
    </edge>
    <edge id=":C_3" function="internal">
        <lane id=":C_3_0" index="0" speed="8.00" length="14.19" shape="151.60,142.80 151.05,146.65 149.40,149.40 146.65,151.05 142.80,151.60"/>
    </edge>
    <edge id=":C_4" function="internal">
        <lane id=":C_4_0" index="0" speed="6.51" length="9.03" shape="142.80,148.40 145.25,148.05 147.00,147.00 148.05,145.25 148.40,142.80"/>
    </edge>
    <edge id=":C_5" function="internal">
        <lane id=":C_5_0" index="0" speed="13.89" length="14.40" shape="142.80,148.40 157.20,148.40"/>
    </edge>

    <edge id="C2E" from="C" to="E" priority="2">
        <lane id="C2E_0" index="0" speed="13.89" length="142.80" shape="157.20,148.40 300.00,148.40"/>
    </edge>
    <edge id="C2S" from="C" to="S" priority="1">
        <lane id="C2S_0" index="0" speed="13.89" length="142.80" shape="148.40,142.80 148.40,0.00"/>
    </edge>
    <edge id="C2W" from="C" to="W" priority="2">
        <lane id="C2W_0" index="0" speed="13.89" length="142.80" shape="142.80,151.60 0.00,151.60"/>
    </edge>
    <edge id="E2C" from="E" to="C" priority="2">
        <lane id="E2C_0" index="0" speed="13.89" length="142.80" shape="300.00,151.60 157.20,151.60"/>
    </edge>
    <edge id="S2C" from="S" to="C" priority="1">
        <lane id="S2C_0" index="0" speed="13.89" length="142.80" shape="151.60,0.00 151.60,142.80"/>
    </edge>
    <edge id="W2C" from="W" to="C" priority="2">
        <lane id="W2C_0" index="0" speed="13.89" length="142.80" shape="0.00,148.40 142.80,148.40"/>
    </edge>

    <junction id="C" type="priority" x="150.00" y="150.00" incLanes="E2C_0 S2C_0 W2C_0" intLanes=":C_0_0 :C_6_0 :C_2_0 :C_3_0 :C_4_0 :C_5_0" shape="157.20,153.20 157.20,146.80 154.98,146.36 154.20,145.80 153.64,145.02 153.31,144.02 153.20,142.80 146.80,142.80 146.36,145.02 145.80,145.80 145.02,146.36 144.02,146.69 142.80,146.80 142.80,153.20">
        <request index="0" response="000000" foes="001000" cont="0"/>
        <request index="1" response="110000" foes="111000" cont="1"/>
        <request index="2" response="100000" foes="100000" cont="0"/>
        <request index="3" response="100011" foes="100011" cont="0"/>
        <request index="4" response="000000" foes="000010" cont="0"/>
        <request index="5" response="000000" foes="001110" cont="0"/>
    </junction>
    <junction id="E" type="dead_end" x="300.00" y="150.00" incLanes="C2E_0" intLanes="" shape="300.00,150.00 300.00,146.80 300.00,150.00"/>
    <junction id="S" type="dead_end" x="150.00" y="0.00" incLanes="C2S_0" intLanes="" shape="150.00,0.00 146.80,0.00 150.00,0.00"/>
    <junction id="W" type="dead_end" x="0.00" y="150.00" incLanes="C2W_0" intLanes="" shape="0.00,150.00 0.00,153.20 0.00,150.00"/>

    <junction id=":C_6_0" type="internal" x="153.20" y="150.96" incLanes=":C_1_0 W2C_0" intLanes=":C_3_0 :C_4_0 :C_5_0"/>

    <connection from="E2C" to="C2W" fromLane="0" toLane="0" via=":C_0_0" dir="s" state="M"/>
    <connection from="E2C" to="C2S" fromLane="0" toLane="0" via=":C_1_0" dir="l" state="m"/>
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

</net>
