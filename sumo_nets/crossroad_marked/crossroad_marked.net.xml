<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-14T02:23:37.033664+00:00 by Eclipse SUMO netconvert 1.28.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="crossroad_marked.nod.xml"/>
        <edge-files value="crossroad_marked.edg.xml"/>
        <connection-files value="crossroad_marked.con.xml"/>
    </input>

    <output>
        <output-file value="crossroad_marked.net.xml"/>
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

    <location netOffset="0.00,0.00" convBoundary="0.00,0.00,180.00,180.00" origBoundary="0.00,0.00,180.00,180.00" projParameter="!"/>

    <edge id=":C_0" function="internal">
        <lane id=":C_0_0" index="0" speed="7.33" length="11.73" shape="85.20,100.40 84.85,96.55 83.80,93.80 82.05,92.15 79.60,91.60"/>
    </edge>
    <edge id=":C_1" function="internal">
        <lane id=":C_1_0" index="0" speed="13.89" length="21.09" shape="85.20,100.40 85.70,93.63 86.80,88.12 87.90,83.55 88.40,79.60"/>
    </edge>
    <edge id=":C_2" function="internal">
        <lane id=":C_2_0" index="0" speed="9.26" length="19.35" shape="88.40,100.40 89.15,95.15 91.40,91.40 95.15,89.15 100.40,88.40"/>
    </edge>
    <edge id=":C_3" function="internal">
        <lane id=":C_3_0" index="0" speed="7.33" length="11.73" shape="100.40,94.80 96.55,95.15 93.80,96.20 92.15,97.95 91.60,100.40"/>
    </edge>
    <edge id=":C_4" function="internal">
        <lane id=":C_4_0" index="0" speed="13.89" length="21.09" shape="100.40,94.80 93.63,94.30 88.12,93.20 83.55,92.10 79.60,91.60"/>
    </edge>
    <edge id=":C_5" function="internal">
        <lane id=":C_5_0" index="0" speed="9.26" length="7.32" shape="100.40,91.60 95.15,90.85 93.42,89.81"/>
    </edge>
    <edge id=":C_12" function="internal">
        <lane id=":C_12_0" index="0" speed="9.26" length="12.03" shape="93.42,89.81 91.40,88.60 89.15,84.85 88.40,79.60"/>
    </edge>
    <edge id=":C_6" function="internal">
        <lane id=":C_6_0" index="0" speed="7.33" length="11.73" shape="94.80,79.60 95.15,83.45 96.20,86.20 97.95,87.85 100.40,88.40"/>
    </edge>
    <edge id=":C_7" function="internal">
        <lane id=":C_7_0" index="0" speed="13.89" length="21.09" shape="94.80,79.60 94.30,86.37 93.20,91.88 92.10,96.45 91.60,100.40"/>
    </edge>
    <edge id=":C_8" function="internal">
        <lane id=":C_8_0" index="0" speed="9.26" length="19.35" shape="91.60,79.60 90.85,84.85 88.60,88.60 84.85,90.85 79.60,91.60"/>
    </edge>
    <edge id=":C_9" function="internal">
        <lane id=":C_9_0" index="0" speed="7.33" length="11.73" shape="79.60,85.20 83.45,84.85 86.20,83.80 87.85,82.05 88.40,79.60"/>
    </edge>
    <edge id=":C_10" function="internal">
        <lane id=":C_10_0" index="0" speed="13.89" length="21.09" shape="79.60,85.20 86.37,85.70 91.88,86.80 96.45,87.90 100.40,88.40"/>
    </edge>
    <edge id=":C_11" function="internal">
        <lane id=":C_11_0" index="0" speed="9.26" length="7.32" shape="79.60,88.40 84.85,89.15 86.58,90.19"/>
    </edge>
    <edge id=":C_13" function="internal">
        <lane id=":C_13_0" index="0" speed="9.26" length="12.03" shape="86.58,90.19 88.60,91.40 90.85,95.15 91.60,100.40"/>
    </edge>
    <edge id=":ME_0" function="internal">
        <lane id=":ME_0_0" index="0" speed="13.89" length="8.00" shape="129.00,94.80 121.00,94.80"/>
    </edge>
    <edge id=":MN_0" function="internal">
        <lane id=":MN_0_0" index="0" speed="13.89" length="8.00" shape="85.20,129.00 85.20,121.00"/>
    </edge>
    <edge id=":MS_0" function="internal">
        <lane id=":MS_0_0" index="0" speed="13.89" length="8.00" shape="94.80,51.00 94.80,59.00"/>
    </edge>
    <edge id=":MW_0" function="internal">
        <lane id=":MW_0_0" index="0" speed="13.89" length="8.00" shape="51.00,85.20 59.00,85.20"/>
    </edge>

    <edge id="C2E" from="C" to="E" priority="3">
        <lane id="C2E_0" index="0" speed="13.89" length="79.60" shape="100.40,88.40 180.00,88.40"/>
    </edge>
    <edge id="C2N" from="C" to="N" priority="1">
        <lane id="C2N_0" index="0" speed="13.89" length="79.60" shape="91.60,100.40 91.60,180.00"/>
    </edge>
    <edge id="C2S" from="C" to="S" priority="1">
        <lane id="C2S_0" index="0" speed="13.89" length="79.60" shape="88.40,79.60 88.40,0.00"/>
    </edge>
    <edge id="C2W" from="C" to="W" priority="3">
        <lane id="C2W_0" index="0" speed="13.89" length="79.60" shape="79.60,91.60 0.00,91.60"/>
    </edge>
    <edge id="E2M" from="E" to="ME" priority="3" shape="180.00,93.20 125.00,93.20">
        <lane id="E2M_0" index="0" speed="13.89" length="51.00" shape="180.00,94.80 129.00,94.80"/>
    </edge>
    <edge id="M2CE" from="ME" to="C" priority="3">
        <lane id="M2CE_0" index="0" speed="13.89" length="20.60" shape="121.00,94.80 100.40,94.80"/>
        <lane id="M2CE_1" index="1" speed="13.89" length="20.60" shape="121.00,91.60 100.40,91.60"/>
    </edge>
    <edge id="M2CN" from="MN" to="C" priority="1">
        <lane id="M2CN_0" index="0" speed="13.89" length="20.60" shape="85.20,121.00 85.20,100.40"/>
        <lane id="M2CN_1" index="1" speed="13.89" length="20.60" shape="88.40,121.00 88.40,100.40"/>
    </edge>
    <edge id="M2CS" from="MS" to="C" priority="1">
        <lane id="M2CS_0" index="0" speed="13.89" length="20.60" shape="94.80,59.00 94.80,79.60"/>
        <lane id="M2CS_1" index="1" speed="13.89" length="20.60" shape="91.60,59.00 91.60,79.60"/>
    </edge>
    <edge id="M2CW" from="MW" to="C" priority="3">
        <lane id="M2CW_0" index="0" speed="13.89" length="20.60" shape="59.00,85.20 79.60,85.20"/>
        <lane id="M2CW_1" index="1" speed="13.89" length="20.60" shape="59.00,88.40 79.60,88.40"/>
    </edge>
    <edge id="N2M" from="N" to="MN" priority="1" shape="86.80,180.00 86.80,125.00">
        <lane id="N2M_0" index="0" speed="13.89" length="51.00" shape="85.20,180.00 85.20,129.00"/>
    </edge>
    <edge id="S2M" from="S" to="MS" priority="1" shape="93.20,0.00 93.20,55.00">
        <lane id="S2M_0" index="0" speed="13.89" length="51.00" shape="94.80,0.00 94.80,51.00"/>
    </edge>
    <edge id="W2M" from="W" to="MW" priority="3" shape="0.00,86.80 55.00,86.80">
        <lane id="W2M_0" index="0" speed="13.89" length="51.00" shape="0.00,85.20 51.00,85.20"/>
    </edge>

    <junction id="C" type="priority" x="90.00" y="90.00" incLanes="M2CN_0 M2CN_1 M2CE_0 M2CE_1 M2CS_0 M2CS_1 M2CW_0 M2CW_1" intLanes=":C_0_0 :C_1_0 :C_2_0 :C_3_0 :C_4_0 :C_12_0 :C_6_0 :C_7_0 :C_8_0 :C_9_0 :C_10_0 :C_13_0" shape="83.60,100.40 93.20,100.40 94.00,98.18 95.00,97.40 96.40,96.84 98.20,96.51 100.40,96.40 100.40,86.80 98.18,86.00 97.40,85.00 96.84,83.60 96.51,81.80 96.40,79.60 86.80,79.60 86.00,81.82 85.00,82.60 83.60,83.16 81.80,83.49 79.60,83.60 79.60,93.20 81.82,94.00 82.60,95.00 83.16,96.40 83.49,98.20">
        <request index="0"  response="000000010000" foes="000100010000" cont="0"/>
        <request index="1"  response="111000110000" foes="111100110000" cont="0"/>
        <request index="2"  response="110011110000" foes="110011110000" cont="0"/>
        <request index="3"  response="000000000000" foes="100010000000" cont="0"/>
        <request index="4"  response="000000000000" foes="100110000111" cont="0"/>
        <request index="5"  response="011000000000" foes="011110000110" cont="1"/>
        <request index="6"  response="010000000000" foes="010000000100" cont="0"/>
        <request index="7"  response="110000111000" foes="110000111100" cont="0"/>
        <request index="8"  response="110000110011" foes="110000110011" cont="0"/>
        <request index="9"  response="000000000000" foes="000000100010" cont="0"/>
        <request index="10" response="000000000000" foes="000111100110" cont="0"/>
        <request index="11" response="000000011000" foes="000110011110" cont="1"/>
    </junction>
    <junction id="E" type="dead_end" x="180.00" y="90.00" incLanes="C2E_0" intLanes="" shape="180.00,93.20 180.00,86.80 180.00,90.00"/>
    <junction id="ME" type="priority" x="125.00" y="90.00" incLanes="E2M_0" intLanes=":ME_0_0" shape="129.00,96.40 129.00,93.20 125.97,92.37 124.03,90.83 122.79,90.24 121.00,90.00 121.00,96.40">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="MN" type="priority" x="90.00" y="125.00" incLanes="N2M_0" intLanes=":MN_0_0" shape="83.60,129.00 86.80,129.00 87.63,125.97 89.17,124.03 89.76,122.79 90.00,121.00 83.60,121.00">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="MS" type="priority" x="90.00" y="55.00" incLanes="S2M_0" intLanes=":MS_0_0" shape="90.00,59.00 96.40,59.00 96.40,51.00 93.20,51.00 92.37,54.03 90.83,55.97 90.24,57.21">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="MW" type="priority" x="55.00" y="90.00" incLanes="W2M_0" intLanes=":MW_0_0" shape="59.00,90.00 59.00,83.60 51.00,83.60 51.00,86.80 54.03,87.63 55.97,89.17 57.21,89.76">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="N" type="dead_end" x="90.00" y="180.00" incLanes="C2N_0" intLanes="" shape="86.80,180.00 93.20,180.00 90.00,180.00"/>
    <junction id="S" type="dead_end" x="90.00" y="0.00" incLanes="C2S_0" intLanes="" shape="93.20,0.00 86.80,0.00 90.00,0.00"/>
    <junction id="W" type="dead_end" x="0.00" y="90.00" incLanes="C2W_0" intLanes="" shape="0.00,86.80 0.00,93.20 0.00,90.00"/>

    <junction id=":C_12_0" type="internal" x="93.42" y="89.81" incLanes=":C_5_0 M2CW_0" intLanes=":C_1_0 :C_2_0 :C_7_0 :C_8_0 :C_9_0 :C_10_0"/>
    <junction id=":C_13_0" type="internal" x="86.58" y="90.19" incLanes=":C_11_0 M2CE_0" intLanes=":C_1_0 :C_2_0 :C_3_0 :C_4_0 :C_7_0 :C_8_0"/>

    <connection from="E2M" to="M2CE" fromLane="0" toLane="0" via=":ME_0_0" dir="s" state="M"/>
    <connection from="M2CE" to="C2N" fromLane="0" toLane="0" via=":C_3_0" dir="r" state="M"/>
    <connection from="M2CE" to="C2W" fromLane="0" toLane="0" via=":C_4_0" dir="s" state="M"/>
    <connection from="M2CE" to="C2S" fromLane="1" toLane="0" via=":C_5_0" dir="l" state="m"/>
    <connection from="M2CN" to="C2W" fromLane="0" toLane="0" via=":C_0_0" dir="r" state="m"/>
    <connection from="M2CN" to="C2S" fromLane="0" toLane="0" via=":C_1_0" dir="s" state="m"/>
    <connection from="M2CN" to="C2E" fromLane="1" toLane="0" via=":C_2_0" dir="l" state="m"/>
    <connection from="M2CS" to="C2E" fromLane="0" toLane="0" via=":C_6_0" dir="r" state="m"/>
    <connection from="M2CS" to="C2N" fromLane="0" toLane="0" via=":C_7_0" dir="s" state="m"/>
    <connection from="M2CS" to="C2W" fromLane="1" toLane="0" via=":C_8_0" dir="l" state="m"/>
    <connection from="M2CW" to="C2S" fromLane="0" toLane="0" via=":C_9_0" dir="r" state="M"/>
    <connection from="M2CW" to="C2E" fromLane="0" toLane="0" via=":C_10_0" dir="s" state="M"/>
    <connection from="M2CW" to="C2N" fromLane="1" toLane="0" via=":C_11_0" dir="l" state="m"/>
    <connection from="N2M" to="M2CN" fromLane="0" toLane="0" via=":MN_0_0" dir="s" state="M"/>
    <connection from="S2M" to="M2CS" fromLane="0" toLane="0" via=":MS_0_0" dir="s" state="M"/>
    <connection from="W2M" to="M2CW" fromLane="0" toLane="0" via=":MW_0_0" dir="s" state="M"/>

    <connection from=":C_0" to="C2W" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_1" to="C2S" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_2" to="C2E" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C_3" to="C2N" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_4" to="C2W" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_5" to="C2S" fromLane="0" toLane="0" via=":C_12_0" dir="l" state="m"/>
    <connection from=":C_12" to="C2S" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C_6" to="C2E" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_7" to="C2N" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_8" to="C2W" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C_9" to="C2S" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_10" to="C2E" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_11" to="C2N" fromLane="0" toLane="0" via=":C_13_0" dir="l" state="m"/>
    <connection from=":C_13" to="C2N" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":ME_0" to="M2CE" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":MN_0" to="M2CN" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":MS_0" to="M2CS" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":MW_0" to="M2CW" fromLane="0" toLane="0" dir="s" state="M"/>

</net>
