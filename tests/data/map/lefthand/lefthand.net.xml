<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-14T02:20:09.877686+00:00 by Eclipse SUMO netconvert 1.28.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="lefthand.nod.xml"/>
        <edge-files value="lefthand.edg.xml"/>
    </input>

    <output>
        <output-file value="lefthand.net.xml"/>
    </output>

    <processing>
        <lefthand value="true"/>
    </processing>

    <junctions>
        <no-turnarounds value="true"/>
    </junctions>

    <pedestrian>
        <crossings.guess value="true"/>
    </pedestrian>

    <report>
        <no-warnings value="true"/>
    </report>

</netconvertConfiguration>
-->

<net version="1.20" junctionCornerDetail="5" walkingareas="true" lefthand="true" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="-420.00,-120.00" convBoundary="0.00,-0.00,160.00,160.00" origBoundary="420.00,120.00,580.00,280.00" projParameter="!"/>

    <edge id=":C_0" function="internal">
        <lane id=":C_0_0" index="0" disallow="pedestrian" speed="6.51" length="9.03" shape="78.40,69.60 78.05,72.05 77.00,73.80 75.25,74.85 72.80,75.20"/>
    </edge>
    <edge id=":C_1" function="internal">
        <lane id=":C_1_0" index="0" disallow="pedestrian" speed="8.33" length="20.80" shape="78.40,69.60 78.40,90.40"/>
    </edge>
    <edge id=":C_2" function="internal">
        <lane id=":C_2_0" index="0" disallow="pedestrian" speed="8.67" length="16.85" shape="78.40,69.60 78.95,74.85 80.60,78.60 83.35,80.85 87.20,81.60"/>
    </edge>
    <edge id=":C_3" function="internal">
        <lane id=":C_3_0" index="0" disallow="pedestrian" speed="6.51" length="4.75" shape="87.20,75.20 84.75,74.85 83.00,73.80 82.88,73.60"/>
    </edge>
    <edge id=":C_4" function="internal">
        <lane id=":C_4_0" index="0" disallow="pedestrian" speed="13.89" length="14.40" shape="87.20,75.20 72.80,75.20"/>
        <lane id=":C_4_1" index="1" disallow="pedestrian" speed="13.89" length="14.40" shape="87.20,78.40 72.80,78.40"/>
    </edge>
    <edge id=":C_6" function="internal">
        <lane id=":C_6_0" index="0" disallow="pedestrian" speed="8.67" length="3.71" shape="87.20,78.40 83.56,79.11"/>
    </edge>
    <edge id=":C_14" function="internal">
        <lane id=":C_14_0" index="0" disallow="pedestrian" speed="6.51" length="4.28" shape="82.88,73.60 81.95,72.05 81.60,69.60"/>
    </edge>
    <edge id=":C_15" function="internal">
        <lane id=":C_15_0" index="0" disallow="pedestrian" speed="8.67" length="13.14" shape="83.56,79.11 83.35,79.15 80.60,81.40 78.95,85.15 78.40,90.40"/>
    </edge>
    <edge id=":C_7" function="internal">
        <lane id=":C_7_0" index="0" disallow="pedestrian" speed="6.51" length="9.03" shape="81.60,90.40 81.95,87.95 83.00,86.20 84.75,85.15 87.20,84.80"/>
    </edge>
    <edge id=":C_8" function="internal">
        <lane id=":C_8_0" index="0" disallow="pedestrian" speed="8.33" length="20.80" shape="81.60,90.40 81.60,69.60"/>
    </edge>
    <edge id=":C_9" function="internal">
        <lane id=":C_9_0" index="0" disallow="pedestrian" speed="8.67" length="16.85" shape="81.60,90.40 81.05,85.15 79.40,81.40 76.65,79.15 72.80,78.40"/>
    </edge>
    <edge id=":C_10" function="internal">
        <lane id=":C_10_0" index="0" disallow="pedestrian" speed="6.51" length="4.75" shape="72.80,84.80 75.25,85.15 77.00,86.20 77.12,86.40"/>
    </edge>
    <edge id=":C_11" function="internal">
        <lane id=":C_11_0" index="0" disallow="pedestrian" speed="13.89" length="14.40" shape="72.80,84.80 87.20,84.80"/>
        <lane id=":C_11_1" index="1" disallow="pedestrian" speed="13.89" length="14.40" shape="72.80,81.60 87.20,81.60"/>
    </edge>
    <edge id=":C_13" function="internal">
        <lane id=":C_13_0" index="0" disallow="pedestrian" speed="8.67" length="3.71" shape="72.80,81.60 76.44,80.89"/>
    </edge>
    <edge id=":C_16" function="internal">
        <lane id=":C_16_0" index="0" disallow="pedestrian" speed="6.51" length="4.28" shape="77.12,86.40 78.05,87.95 78.40,90.40"/>
    </edge>
    <edge id=":C_17" function="internal">
        <lane id=":C_17_0" index="0" disallow="pedestrian" speed="8.67" length="13.14" shape="76.44,80.89 76.65,80.85 79.40,78.60 81.05,74.85 81.60,69.60"/>
    </edge>
    <edge id=":C_c0" function="crossing" crossingEdges="C2S S2C">
        <lane id=":C_c0_0" index="0" allow="pedestrian" speed="2.78" length="6.40" width="4.00" shape="83.20,71.60 76.80,71.60" outlineShape="83.30,-69.60 76.70,-69.60 76.69,-70.82 76.36,-71.82 75.80,-72.60 75.02,-73.16 74.69,-73.27 76.80,-73.60 83.20,-73.60 85.31,-73.27 84.98,-73.16 84.20,-72.60 83.64,-71.82 83.31,-70.82"/>
    </edge>
    <edge id=":C_c1" function="crossing" crossingEdges="C2E E2C">
        <lane id=":C_c1_0" index="0" allow="pedestrian" speed="2.78" length="12.80" width="4.00" shape="85.20,86.40 85.20,73.60" outlineShape="87.20,-86.50 87.20,-73.50 85.98,-73.49 84.98,-73.16 84.20,-72.60 83.64,-71.82 83.53,-71.49 83.20,-73.60 83.20,-86.40 83.53,-88.51 83.64,-88.18 84.20,-87.40 84.98,-86.84 85.98,-86.51"/>
    </edge>
    <edge id=":C_c2" function="crossing" crossingEdges="C2N N2C">
        <lane id=":C_c2_0" index="0" allow="pedestrian" speed="2.78" length="6.40" width="4.00" shape="76.80,88.40 83.20,88.40" outlineShape="76.70,-90.40 83.30,-90.40 83.31,-89.18 83.64,-88.18 84.20,-87.40 84.98,-86.84 85.31,-86.73 83.20,-86.40 76.80,-86.40 74.69,-86.73 75.02,-86.84 75.80,-87.40 76.36,-88.18 76.69,-89.18"/>
    </edge>
    <edge id=":C_c3" function="crossing" crossingEdges="C2W W2C">
        <lane id=":C_c3_0" index="0" allow="pedestrian" speed="2.78" length="12.80" width="4.00" shape="74.80,73.60 74.80,86.40" outlineShape="72.80,-73.50 72.80,-86.50 74.02,-86.51 75.02,-86.84 75.80,-87.40 76.36,-88.18 76.47,-88.51 76.80,-86.40 76.80,-73.60 76.47,-71.49 76.36,-71.82 75.80,-72.60 75.02,-73.16 74.02,-73.49"/>
    </edge>
    <edge id=":C_w0" function="walkingarea">
        <lane id=":C_w0_0" index="0" allow="pedestrian" speed="2.78" length="3.30" width="4.00" shape="72.80,73.60 72.80,71.60 74.80,69.60 76.80,69.60 76.69,70.82 76.36,71.82 75.80,72.60 75.02,73.16 74.02,73.49"/>
    </edge>
    <edge id=":C_w1" function="walkingarea">
        <lane id=":C_w1_0" index="0" allow="pedestrian" speed="2.78" length="3.30" width="4.00" shape="83.20,69.60 85.20,69.60 87.20,71.60 87.20,73.60 85.98,73.49 84.98,73.16 84.20,72.60 83.64,71.82 83.31,70.82"/>
    </edge>
    <edge id=":C_w2" function="walkingarea">
        <lane id=":C_w2_0" index="0" allow="pedestrian" speed="2.78" length="3.30" width="4.00" shape="87.20,86.40 87.20,88.40 85.20,90.40 83.20,90.40 83.31,89.18 83.64,88.18 84.20,87.40 84.98,86.84 85.98,86.51"/>
    </edge>
    <edge id=":C_w3" function="walkingarea">
        <lane id=":C_w3_0" index="0" allow="pedestrian" speed="2.78" length="3.30" width="4.00" shape="76.80,90.40 74.80,90.40 72.80,88.40 72.80,86.40 74.02,86.51 75.02,86.84 75.80,87.40 76.36,88.18 76.69,89.18"/>
    </edge>
    <edge id=":E_w0" function="walkingarea">
        <lane id=":E_w0_0" index="0" allow="pedestrian" speed="2.78" length="14.80" width="2.00" shape="160.00,73.60 160.00,71.60 160.00,88.40 160.00,86.40"/>
    </edge>
    <edge id=":N_w0" function="walkingarea">
        <lane id=":N_w0_0" index="0" allow="pedestrian" speed="2.78" length="8.40" width="2.00" shape="83.20,160.00 85.20,160.00 74.80,160.00 76.80,160.00"/>
    </edge>
    <edge id=":S_w0" function="walkingarea">
        <lane id=":S_w0_0" index="0" allow="pedestrian" speed="2.78" length="8.40" width="2.00" shape="76.80,0.00 74.80,0.00 85.20,0.00 83.20,0.00"/>
    </edge>
    <edge id=":W_w0" function="walkingarea">
        <lane id=":W_w0_0" index="0" allow="pedestrian" speed="2.78" length="14.80" width="2.00" shape="0.00,86.40 0.00,88.40 0.00,71.60 0.00,73.60"/>
    </edge>

    <edge id="C2E" from="C" to="E" priority="3">
        <lane id="C2E_0" index="0" allow="pedestrian" speed="13.89" length="72.80" width="2.00" shape="87.20,87.40 160.00,87.40"/>
        <lane id="C2E_1" index="1" disallow="pedestrian" speed="13.89" length="72.80" shape="87.20,84.80 160.00,84.80"/>
        <lane id="C2E_2" index="2" disallow="pedestrian" speed="13.89" length="72.80" shape="87.20,81.60 160.00,81.60"/>
    </edge>
    <edge id="C2N" from="C" to="N" priority="1">
        <lane id="C2N_0" index="0" allow="pedestrian" speed="8.33" length="69.60" width="2.00" shape="75.80,90.40 75.80,160.00"/>
        <lane id="C2N_1" index="1" disallow="pedestrian" speed="8.33" length="69.60" shape="78.40,90.40 78.40,160.00"/>
    </edge>
    <edge id="C2S" from="C" to="S" priority="1">
        <lane id="C2S_0" index="0" allow="pedestrian" speed="8.33" length="69.60" width="2.00" shape="84.20,69.60 84.20,0.00"/>
        <lane id="C2S_1" index="1" disallow="pedestrian" speed="8.33" length="69.60" shape="81.60,69.60 81.60,0.00"/>
    </edge>
    <edge id="C2W" from="C" to="W" priority="3">
        <lane id="C2W_0" index="0" allow="pedestrian" speed="13.89" length="72.80" width="2.00" shape="72.80,72.60 0.00,72.60"/>
        <lane id="C2W_1" index="1" disallow="pedestrian" speed="13.89" length="72.80" shape="72.80,75.20 0.00,75.20"/>
        <lane id="C2W_2" index="2" disallow="pedestrian" speed="13.89" length="72.80" shape="72.80,78.40 0.00,78.40"/>
    </edge>
    <edge id="E2C" from="E" to="C" priority="3">
        <lane id="E2C_0" index="0" allow="pedestrian" speed="13.89" length="72.80" width="2.00" shape="160.00,72.60 87.20,72.60"/>
        <lane id="E2C_1" index="1" disallow="pedestrian" speed="13.89" length="72.80" shape="160.00,75.20 87.20,75.20"/>
        <lane id="E2C_2" index="2" disallow="pedestrian" speed="13.89" length="72.80" shape="160.00,78.40 87.20,78.40"/>
    </edge>
    <edge id="N2C" from="N" to="C" priority="1">
        <lane id="N2C_0" index="0" allow="pedestrian" speed="8.33" length="69.60" width="2.00" shape="84.20,160.00 84.20,90.40"/>
        <lane id="N2C_1" index="1" disallow="pedestrian" speed="8.33" length="69.60" shape="81.60,160.00 81.60,90.40"/>
    </edge>
    <edge id="S2C" from="S" to="C" priority="1">
        <lane id="S2C_0" index="0" allow="pedestrian" speed="8.33" length="69.60" width="2.00" shape="75.80,0.00 75.80,69.60"/>
        <lane id="S2C_1" index="1" disallow="pedestrian" speed="8.33" length="69.60" shape="78.40,0.00 78.40,69.60"/>
    </edge>
    <edge id="W2C" from="W" to="C" priority="3">
        <lane id="W2C_0" index="0" allow="pedestrian" speed="13.89" length="72.80" width="2.00" shape="0.00,87.40 72.80,87.40"/>
        <lane id="W2C_1" index="1" disallow="pedestrian" speed="13.89" length="72.80" shape="0.00,84.80 72.80,84.80"/>
        <lane id="W2C_2" index="2" disallow="pedestrian" speed="13.89" length="72.80" shape="0.00,81.60 72.80,81.60"/>
    </edge>

    <junction id="C" type="priority" x="80.00" y="80.00" incLanes="S2C_0 S2C_1 E2C_0 E2C_1 E2C_2 N2C_0 N2C_1 W2C_0 W2C_1 W2C_2 :C_w1_0 :C_w2_0 :C_w3_0 :C_w0_0" intLanes=":C_0_0 :C_1_0 :C_2_0 :C_14_0 :C_4_0 :C_4_1 :C_15_0 :C_7_0 :C_8_0 :C_9_0 :C_16_0 :C_11_0 :C_11_1 :C_17_0 :C_c0_0 :C_c1_0 :C_c2_0 :C_c3_0" shape="74.80,69.60 85.20,69.60 85.42,70.71 85.70,71.10 86.09,71.38 86.59,71.54 87.20,71.60 87.20,88.40 86.09,88.62 85.70,88.90 85.42,89.29 85.26,89.79 85.20,90.40 74.80,90.40 74.58,89.29 74.30,88.90 73.91,88.62 73.41,88.46 72.80,88.40 72.80,71.60 73.91,71.38 74.30,71.10 74.58,70.71 74.74,70.21">
        <request index="0"  response="100000000000110000" foes="100100000000110000" cont="0"/>
        <request index="1"  response="000011110001110000" foes="010111111001110000" cont="0"/>
        <request index="2"  response="001011100101110000" foes="001111100101110000" cont="0"/>
        <request index="3"  response="000100000000000000" foes="001110000100000000" cont="1"/>
        <request index="4"  response="000000000000000000" foes="101010001100000111" cont="0"/>
        <request index="5"  response="000000000000000000" foes="101010001100000111" cont="0"/>
        <request index="6"  response="010001110000000000" foes="011001111100000110" cont="1"/>
        <request index="7"  response="001001100000000000" foes="011001100000000000" cont="0"/>
        <request index="8"  response="000011100001111000" foes="010111100001111100" cont="0"/>
        <request index="9"  response="100011100001110010" foes="110011100001110010" cont="0"/>
        <request index="10" response="010000000000000000" foes="110000000001000010" cont="1"/>
        <request index="11" response="000000000000000000" foes="101000001111000110" cont="0"/>
        <request index="12" response="000000000000000000" foes="101000001111000110" cont="0"/>
        <request index="13" response="000100000000111000" foes="100100001100111110" cont="1"/>
        <request index="14" response="000000000100000111" foes="000010000100001111" cont="0"/>
        <request index="15" response="000001100001111000" foes="000001100011111100" cont="0"/>
        <request index="16" response="000000001110000010" foes="000000011111000010" cont="0"/>
        <request index="17" response="000011110000110000" foes="000011111000110001" cont="0"/>
    </junction>
    <junction id="E" type="dead_end" x="160.00" y="80.00" incLanes="C2E_0 C2E_1 C2E_2" intLanes="" shape="160.00,80.00 160.00,88.40 160.00,80.00"/>
    <junction id="N" type="dead_end" x="80.00" y="160.00" incLanes="C2N_0 C2N_1" intLanes="" shape="80.00,160.00 74.80,160.00 80.00,160.00"/>
    <junction id="S" type="dead_end" x="80.00" y="-0.00" incLanes="C2S_0 C2S_1" intLanes="" shape="80.00,0.00 85.20,0.00 80.00,0.00"/>
    <junction id="W" type="dead_end" x="0.00" y="80.00" incLanes="C2W_0 C2W_1 C2W_2" intLanes="" shape="0.00,80.00 0.00,71.60 0.00,80.00"/>

    <junction id=":C_14_0" type="internal" x="82.88" y="73.60" incLanes=":C_3_0" intLanes=":C_8_0 :C_13_0 :C_c0_0 :C_c1_0"/>
    <junction id=":C_15_0" type="internal" x="83.56" y="79.11" incLanes=":C_6_0 W2C_1 W2C_2" intLanes=":C_1_0 :C_2_0 :C_8_0 :C_9_0 :C_10_0 :C_11_0 :C_11_1 :C_c1_0 :C_c2_0"/>
    <junction id=":C_16_0" type="internal" x="77.12" y="86.40" incLanes=":C_10_0" intLanes=":C_1_0 :C_6_0 :C_c2_0 :C_c3_0"/>
    <junction id=":C_17_0" type="internal" x="76.44" y="80.89" incLanes=":C_13_0 E2C_1 E2C_2" intLanes=":C_1_0 :C_2_0 :C_3_0 :C_4_0 :C_4_1 :C_8_0 :C_9_0 :C_c0_0 :C_c3_0"/>

    <connection from="E2C" to="C2S" fromLane="1" toLane="1" via=":C_3_0" dir="l" state="m"/>
    <connection from="E2C" to="C2W" fromLane="1" toLane="1" via=":C_4_0" dir="s" state="M"/>
    <connection from="E2C" to="C2W" fromLane="2" toLane="2" via=":C_4_1" dir="s" state="M"/>
    <connection from="E2C" to="C2N" fromLane="2" toLane="1" via=":C_6_0" dir="r" state="m"/>
    <connection from="N2C" to="C2E" fromLane="1" toLane="1" via=":C_7_0" dir="l" state="m"/>
    <connection from="N2C" to="C2S" fromLane="1" toLane="1" via=":C_8_0" dir="s" state="m"/>
    <connection from="N2C" to="C2W" fromLane="1" toLane="2" via=":C_9_0" dir="r" state="m"/>
    <connection from="S2C" to="C2W" fromLane="1" toLane="1" via=":C_0_0" dir="l" state="m"/>
    <connection from="S2C" to="C2N" fromLane="1" toLane="1" via=":C_1_0" dir="s" state="m"/>
    <connection from="S2C" to="C2E" fromLane="1" toLane="2" via=":C_2_0" dir="r" state="m"/>
    <connection from="W2C" to="C2N" fromLane="1" toLane="1" via=":C_10_0" dir="l" state="m"/>
    <connection from="W2C" to="C2E" fromLane="1" toLane="1" via=":C_11_0" dir="s" state="M"/>
    <connection from="W2C" to="C2E" fromLane="2" toLane="2" via=":C_11_1" dir="s" state="M"/>
    <connection from="W2C" to="C2S" fromLane="2" toLane="1" via=":C_13_0" dir="r" state="m"/>

    <connection from=":C_0" to="C2W" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":C_1" to="C2N" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":C_2" to="C2E" fromLane="0" toLane="2" dir="r" state="M"/>
    <connection from=":C_3" to="C2S" fromLane="0" toLane="1" via=":C_14_0" dir="l" state="m"/>
    <connection from=":C_14" to="C2S" fromLane="0" toLane="1" dir="l" state="m"/>
    <connection from=":C_4" to="C2W" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":C_4" to="C2W" fromLane="1" toLane="2" dir="s" state="M"/>
    <connection from=":C_6" to="C2N" fromLane="0" toLane="1" via=":C_15_0" dir="r" state="m"/>
    <connection from=":C_15" to="C2N" fromLane="0" toLane="1" dir="r" state="m"/>
    <connection from=":C_7" to="C2E" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":C_8" to="C2S" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":C_9" to="C2W" fromLane="0" toLane="2" dir="r" state="M"/>
    <connection from=":C_10" to="C2N" fromLane="0" toLane="1" via=":C_16_0" dir="l" state="m"/>
    <connection from=":C_16" to="C2N" fromLane="0" toLane="1" dir="l" state="m"/>
    <connection from=":C_11" to="C2E" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":C_11" to="C2E" fromLane="1" toLane="2" dir="s" state="M"/>
    <connection from=":C_13" to="C2S" fromLane="0" toLane="1" via=":C_17_0" dir="r" state="m"/>
    <connection from=":C_17" to="C2S" fromLane="0" toLane="1" dir="r" state="m"/>

    <connection from=":C_c0" to=":C_w0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_c1" to=":C_w1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_c2" to=":C_w2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_c3" to=":C_w3" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_w0" to=":C_c3" fromLane="0" toLane="0" dir="s" state="m"/>
    <connection from=":C_w0" to="C2W" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="S2C" to=":C_w0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_w1" to=":C_c0" fromLane="0" toLane="0" dir="s" state="m"/>
    <connection from=":C_w1" to="C2S" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="E2C" to=":C_w1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_w2" to=":C_c1" fromLane="0" toLane="0" dir="s" state="m"/>
    <connection from=":C_w2" to="C2E" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="N2C" to=":C_w2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_w3" to=":C_c2" fromLane="0" toLane="0" dir="s" state="m"/>
    <connection from=":C_w3" to="C2N" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="W2C" to=":C_w3" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":E_w0" to="E2C" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="C2E" to=":E_w0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":N_w0" to="N2C" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="C2N" to=":N_w0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":S_w0" to="S2C" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="C2S" to=":S_w0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":W_w0" to="W2C" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="C2W" to=":W_w0" fromLane="0" toLane="0" dir="s" state="M"/>
</net>
