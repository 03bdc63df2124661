<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-14T02:20:09.686060+00:00 by Eclipse SUMO netconvert 1.28.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="crossroad.nod.xml"/>
        <edge-files value="crossroad.edg.xml"/>
        <connection-files value="crossroad.con.xml"/>
    </input>

    <output>
        <output-file value="crossroad.net.xml"/>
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

    <location netOffset="100.00,100.00" convBoundary="0.00,0.00,200.00,200.00" origBoundary="-100.00,-100.00,100.00,100.00" projParameter="!"/>

    <edge id=":C_0" function="internal">
        <lane id=":C_0_0" index="0" speed="7.33" length="11.73" shape="95.20,110.40 94.85,106.55 93.80,103.80 92.05,102.15 89.60,101.60"/>
    </edge>
    <edge id=":C_1" function="internal">
        <lane id=":C_1_0" index="0" speed="13.89" length="21.09" shape="95.20,110.40 95.70,103.63 96.80,98.12 97.90,93.55 98.40,89.60"/>
    </edge>
    <edge id=":C_2" function="internal">
        <lane id=":C_2_0" index="0" speed="9.26" length="7.14" shape="98.40,110.40 99.15,105.15 100.10,103.57"/>
    </edge>
    <edge id=":C_12" function="internal">
        <lane id=":C_12_0" index="0" speed="9.26" length="12.21" shape="100.10,103.57 101.40,101.40 105.15,99.15 110.40,98.40"/>
    </edge>
    <edge id=":C_3" function="internal">
        <lane id=":C_3_0" index="0" speed="7.29" length="11.60" width="3.50" shape="110.40,104.80 106.62,105.15 103.91,106.20 102.29,107.95 101.75,110.40"/>
    </edge>
    <edge id=":C_4" function="internal">
        <lane id=":C_4_0" index="0" speed="13.89" length="21.09" shape="110.40,104.80 103.63,104.30 98.12,103.20 93.55,102.10 89.60,101.60"/>
    </edge>
    <edge id=":C_5" function="internal">
        <lane id=":C_5_0" index="0" speed="9.26" length="7.32" shape="110.40,101.60 105.15,100.85 103.42,99.81"/>
    </edge>
    <edge id=":C_13" function="internal">
        <lane id=":C_13_0" index="0" speed="9.26" length="12.03" shape="103.42,99.81 101.40,98.60 99.15,94.85 98.40,89.60"/>
    </edge>
    <edge id=":C_6" function="internal">
        <lane id=":C_6_0" index="0" speed="7.33" length="11.73" shape="104.80,89.60 105.15,93.45 106.20,96.20 107.95,97.85 110.40,98.40"/>
    </edge>
    <edge id=":C_7" function="internal">
        <lane id=":C_7_0" index="0" speed="13.89" length="21.06" width="3.50" shape="104.80,89.60 104.32,96.37 103.28,101.88 102.23,106.45 101.75,110.40"/>
    </edge>
    <edge id=":C_8" function="internal">
        <lane id=":C_8_0" index="0" speed="9.26" length="7.32" shape="101.60,89.60 100.85,94.85 99.81,96.58"/>
    </edge>
    <edge id=":C_14" function="internal">
        <lane id=":C_14_0" index="0" speed="9.26" length="12.03" shape="99.81,96.58 98.60,98.60 94.85,100.85 89.60,101.60"/>
    </edge>
    <edge id=":C_9" function="internal">
        <lane id=":C_9_0" index="0" speed="7.33" length="11.73" shape="89.60,95.20 93.45,94.85 96.20,93.80 97.85,92.05 98.40,89.60"/>
    </edge>
    <edge id=":C_10" function="internal">
        <lane id=":C_10_0" index="0" speed="13.89" length="21.09" shape="89.60,95.20 96.37,95.70 101.88,96.80 106.45,97.90 110.40,98.40"/>
    </edge>
    <edge id=":C_11" function="internal">
        <lane id=":C_11_0" index="0" speed="9.29" length="7.48" width="3.50" shape="89.60,98.40 94.92,99.15 96.73,100.22"/>
    </edge>
    <edge id=":C_15" function="internal">
        <lane id=":C_15_0" index="0" speed="9.29" length="12.00" width="3.50" shape="96.73,100.22 98.71,101.40 100.99,105.15 101.75,110.40"/>
    </edge>

    <edge id="C2E" from="C" to="E" priority="-1">
        <lane id="C2E_0" index="0" speed="13.89" length="89.60" shape="110.40,98.40 200.00,98.40"/>
    </edge>
    <edge id="C2N" from="C" to="N" priority="-1">
        <lane id="C2N_0" index="0" speed="13.89" length="89.60" width="3.50" shape="101.75,110.40 101.75,200.00"/>
    </edge>
    <edge id="C2S" from="C" to="S" priority="-1">
        <lane id="C2S_0" index="0" speed="13.89" length="89.60" shape="98.40,89.60 98.40,0.00"/>
    </edge>
    <edge id="C2W" from="C" to="W" priority="-1">
        <lane id="C2W_0" index="0" speed="13.89" length="89.60" shape="89.60,101.60 0.00,101.60"/>
    </edge>
    <edge id="E2C" from="E" to="C" priority="-1">
        <lane id="E2C_0" index="0" speed="13.89" length="89.60" shape="200.00,104.80 110.40,104.80"/>
        <lane id="E2C_1" index="1" speed="13.89" length="89.60" shape="200.00,101.60 110.40,101.60"/>
    </edge>
    <edge id="N2C" from="N" to="C" priority="-1">
        <lane id="N2C_0" index="0" speed="13.89" length="89.60" shape="95.20,200.00 95.20,110.40"/>
        <lane id="N2C_1" index="1" speed="13.89" length="89.60" shape="98.40,200.00 98.40,110.40"/>
    </edge>
    <edge id="S2C" from="S" to="C" priority="-1">
        <lane id="S2C_0" index="0" speed="13.89" length="89.60" shape="104.80,0.00 104.80,89.60"/>
        <lane id="S2C_1" index="1" speed="13.89" length="89.60" shape="101.60,0.00 101.60,89.60"/>
    </edge>
    <edge id="W2C" from="W" to="C" priority="-1">
        <lane id="W2C_0" index="0" speed="13.89" length="89.60" shape="0.00,95.20 89.60,95.20" changeLeft="emergency"/>
        <lane id="W2C_1" index="1" speed="13.89" length="89.60" shape="0.00,98.40 89.60,98.40" changeRight="emergency authority"/>
    </edge>

    <tlLogic id="C" type="static" programID="0" offset="0">
        <phase duration="33" state="GGgrrrGGgrrr"/>
        <phase duration="3"  state="yygrrryygrrr"/>
        <phase duration="6"  state="rrGrrrrrGrrr"/>
        <phase duration="3"  state="rryrrrrryrrr"/>
        <phase duration="33" state="rrrGGgrrrGGg"/>
        <phase duration="3"  state="rrryygrrryyg"/>
        <phase duration="6"  state="rrrrrGrrrrrG"/>
        <phase duration="3"  state="rrrrryrrrrry"/>
    </tlLogic>

    <junction id="C" type="traffic_light" x="100.00" y="100.00" incLanes="N2C_0 N2C_1 E2C_0 E2C_1 S2C_0 S2C_1 W2C_0 W2C_1" intLanes=":C_0_0 :C_1_0 :C_12_0 :C_3_0 :C_4_0 :C_13_0 :C_6_0 :C_7_0 :C_14_0 :C_9_0 :C_10_0 :C_15_0" shape="93.60,110.40 103.50,110.40 104.27,108.18 105.22,107.40 106.57,106.84 108.29,106.51 110.40,106.40 110.40,96.80 108.18,96.00 107.40,95.00 106.84,93.60 106.51,91.80 106.40,89.60 96.80,89.60 96.00,91.82 95.00,92.60 93.60,93.16 91.80,93.49 89.60,93.60 89.60,103.20 91.82,104.00 92.60,105.00 93.16,106.40 93.49,108.20">
        <request index="0"  response="000000000000" foes="000100010000" cont="0"/>
        <request index="1"  response="100000100000" foes="111100110000" cont="0"/>
        <request index="2"  response="100011100000" foes="110011110000" cont="1"/>
        <request index="3"  response="000010000000" foes="100010000000" cont="0"/>
        <request index="4"  response="000110000111" foes="100110000111" cont="0"/>
        <request index="5"  response="011110000110" foes="011110000110" cont="1"/>
        <request index="6"  response="000000000000" foes="010000000100" cont="0"/>
        <request index="7"  response="100000100000" foes="110000111100" cont="0"/>
        <request index="8"  response="100000100011" foes="110000110011" cont="1"/>
        <request index="9"  response="000000000010" foes="000000100010" cont="0"/>
        <request index="10" response="000111000110" foes="000111100110" cont="0"/>
        <request index="11" response="000110011110" foes="000110011110" cont="1"/>
    </junction>
    <junction id="E" type="dead_end" x="200.00" y="100.00" incLanes="C2E_0" intLanes="" shape="200.00,100.00 200.00,96.80 200.00,100.00"/>
    <junction id="N" type="dead_end" x="100.00" y="200.00" incLanes="C2N_0" intLanes="" shape="100.00,200.00 103.50,200.00 100.00,200.00"/>
    <junction id="S" type="dead_end" x="100.00" y="0.00" incLanes="C2S_0" intLanes="" shape="100.00,0.00 96.80,0.00 100.00,0.00"/>
    <junction id="W" type="dead_end" x="0.00" y="100.00" incLanes="C2W_0" intLanes="" shape="0.00,100.00 0.00,103.20 0.00,100.00"/>

    <junction id=":C_12_0" type="internal" x="100.10" y="103.57" incLanes=":C_2_0 S2C_0" intLanes=":C_4_0 :C_5_0 :C_6_0 :C_7_0 :C_10_0 :C_11_0"/>
    <junction id=":C_13_0" type="internal" x="103.42" y="99.81" incLanes=":C_5_0 W2C_0" intLanes=":C_1_0 :C_2_0 :C_7_0 :C_8_0 :C_9_0 :C_10_0"/>
    <junction id=":C_14_0" type="internal" x="99.81" y="96.58" incLanes=":C_8_0 N2C_0" intLanes=":C_0_0 :C_1_0 :C_4_0 :C_5_0 :C_10_0 :C_11_0"/>
    <junction id=":C_15_0" type="internal" x="96.73" y="100.22" incLanes=":C_11_0 E2C_0" intLanes=":C_1_0 :C_2_0 :C_3_0 :C_4_0 :C_7_0 :C_8_0"/>

    <connection from="E2C" to="C2N" fromLane="0" toLane="0" via=":C_3_0" tl="C" linkIndex="3" dir="r" state="o"/>
    <connection from="E2C" to="C2W" fromLane="0" toLane="0" via=":C_4_0" tl="C" linkIndex="4" dir="s" state="o"/>
    <connection from="E2C" to="C2S" fromLane="1" toLane="0" via=":C_5_0" tl="C" linkIndex="5" dir="l" state="o"/>
    <connection from="N2C" to="C2W" fromLane="0" toLane="0" via=":C_0_0" tl="C" linkIndex="0" dir="r" state="O"/>
    <connection from="N2C" to="C2S" fromLane="0" toLane="0" via=":C_1_0" tl="C" linkIndex="1" dir="s" state="O"/>
    <connection from="N2C" to="C2E" fromLane="1" toLane="0" via=":C_2_0" tl="C" linkIndex="2" dir="l" state="o"/>
    <connection from="S2C" to="C2E" fromLane="0" toLane="0" via=":C_6_0" tl="C" linkIndex="6" dir="r" state="O"/>
    <connection from="S2C" to="C2N" fromLane="0" toLane="0" via=":C_7_0" tl="C" linkIndex="7" dir="s" state="O"/>
    <connection from="S2C" to="C2W" fromLane="1" toLane="0" via=":C_8_0" tl="C" linkIndex="8" dir="l" state="o"/>
    <connection from="W2C" to="C2S" fromLane="0" toLane="0" via=":C_9_0" tl="C" linkIndex="9" dir="r" state="o"/>
    <connection from="W2C" to="C2E" fromLane="0" toLane="0" via=":C_10_0" tl="C" linkIndex="10" dir="s" state="o"/>
    <connection from="W2C" to="C2N" fromLane="1" toLane="0" via=":C_11_0" tl="C" linkIndex="11" dir="l" state="o"/>

    <connection from=":C_0" to="C2W" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_1" to="C2S" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_2" to="C2E" fromLane="0" toLane="0" via=":C_12_0" dir="l" state="m"/>
    <connection from=":C_12" to="C2E" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C_3" to="C2N" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_4" to="C2W" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_5" to="C2S" fromLane="0" toLane="0" via=":C_13_0" dir="l" state="m"/>
    <connection from=":C_13" to="C2S" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C_6" to="C2E" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_7" to="C2N" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_8" to="C2W" fromLane="0" toLane="0" via=":C_14_0" dir="l" state="m"/>
    <connection from=":C_14" to="C2W" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C_9" to="C2S" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_10" to="C2E" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_11" to="C2N" fromLane="0" toLane="0" via=":C_15_0" dir="l" state="m"/>
    <connection from=":C_15" to="C2N" fromLane="0" toLane="0" dir="l" state="M"/>

</net>
