<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-14T02:20:10.071579+00:00 by Eclipse SUMO netconvert 1.28.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="roundabout.nod.xml"/>
        <edge-files value="roundabout.edg.xml"/>
    </input>

    <output>
        <output-file value="roundabout.net.xml"/>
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

    <location netOffset="120.00,120.00" convBoundary="0.00,0.00,240.00,240.00" origBoundary="-120.00,-120.00,120.00,120.00" projParameter="!"/>

    <edge id=":E1_0" function="internal">
        <lane id=":E1_0_0" index="0" speed="7.24" length="7.99" shape="146.32,121.60 144.54,121.90 142.98,122.80 141.65,124.31 140.54,126.41"/>
    </edge>
    <edge id=":E1_1" function="internal">
        <lane id=":E1_1_0" index="0" speed="7.24" length="7.99" shape="140.54,113.59 141.65,115.69 142.98,117.20 144.54,118.10 146.32,118.40"/>
    </edge>
    <edge id=":E1_2" function="internal">
        <lane id=":E1_2_0" index="0" speed="8.33" length="13.16" shape="140.54,113.59 141.54,116.79 141.87,120.00 141.54,123.21 140.54,126.41"/>
    </edge>
    <edge id=":N1_0" function="internal">
        <lane id=":N1_0_0" index="0" speed="7.24" length="7.99" shape="118.40,146.32 118.10,144.54 117.20,142.98 115.69,141.65 113.59,140.54"/>
    </edge>
    <edge id=":N1_1" function="internal">
        <lane id=":N1_1_0" index="0" speed="7.24" length="7.99" shape="126.41,140.54 124.31,141.65 122.80,142.98 121.90,144.54 121.60,146.32"/>
    </edge>
    <edge id=":N1_2" function="internal">
        <lane id=":N1_2_0" index="0" speed="8.33" length="13.16" shape="126.41,140.54 123.21,141.54 120.00,141.87 116.79,141.54 113.59,140.54"/>
    </edge>
    <edge id=":S1_0" function="internal">
        <lane id=":S1_0_0" index="0" speed="7.24" length="7.99" shape="121.60,93.68 121.90,95.46 122.80,97.02 124.31,98.35 126.41,99.46"/>
    </edge>
    <edge id=":S1_1" function="internal">
        <lane id=":S1_1_0" index="0" speed="7.24" length="7.99" shape="113.59,99.46 115.69,98.35 117.20,97.02 118.10,95.46 118.40,93.68"/>
    </edge>
    <edge id=":S1_2" function="internal">
        <lane id=":S1_2_0" index="0" speed="8.33" length="13.16" shape="113.59,99.46 116.79,98.46 120.00,98.13 123.21,98.46 126.41,99.46"/>
    </edge>
    <edge id=":W1_0" function="internal">
        <lane id=":W1_0_0" index="0" speed="7.24" length="7.99" shape="99.46,126.41 98.35,124.31 97.02,122.80 95.46,121.90 93.68,121.60"/>
    </edge>
    <edge id=":W1_1" function="internal">
        <lane id=":W1_1_0" index="0" speed="8.33" length="13.16" shape="99.46,126.41 98.46,123.21 98.13,120.00 98.46,116.79 99.46,113.59"/>
    </edge>
    <edge id=":W1_2" function="internal">
        <lane id=":W1_2_0" index="0" speed="7.24" length="7.99" shape="93.68,118.40 95.46,118.10 97.02,117.20 98.35,115.69 99.46,113.59"/>
    </edge>

    <edge id="E1N1" from="E1" to="N1" priority="5" shape="140.00,120.00 139.32,125.18 137.32,130.00 134.14,134.14 130.00,137.32 125.18,139.32 120.00,140.00">
        <lane id="E1N1_0" index="0" speed="8.33" length="20.80" shape="140.54,126.41 138.72,130.81 135.28,135.28 130.81,138.72 126.41,140.54"/>
    </edge>
    <edge id="E2R" from="E" to="E1" priority="2">
        <lane id="E2R_0" index="0" speed="13.89" length="93.68" shape="240.00,121.60 146.32,121.60"/>
    </edge>
    <edge id="N1W1" from="N1" to="W1" priority="5" shape="120.00,140.00 114.82,139.32 110.00,137.32 105.86,134.14 102.68,130.00 100.68,125.18 100.00,120.00">
        <lane id="N1W1_0" index="0" speed="8.33" length="20.80" shape="113.59,140.54 109.19,138.72 104.72,135.28 101.28,130.81 99.46,126.41"/>
    </edge>
    <edge id="N2R" from="N" to="N1" priority="2">
        <lane id="N2R_0" index="0" speed="13.89" length="93.68" shape="118.40,240.00 118.40,146.32"/>
    </edge>
    <edge id="R2E" from="E1" to="E" priority="2">
        <lane id="R2E_0" index="0" speed="13.89" length="93.68" shape="146.32,118.40 240.00,118.40"/>
    </edge>
    <edge id="R2N" from="N1" to="N" priority="2">
        <lane id="R2N_0" index="0" speed="13.89" length="93.68" shape="121.60,146.32 121.60,240.00"/>
    </edge>
    <edge id="R2S" from="S1" to="S" priority="2">
        <lane id="R2S_0" index="0" speed="13.89" length="93.68" shape="118.40,93.68 118.40,0.00"/>
    </edge>
    <edge id="R2W" from="W1" to="W" priority="2">
        <lane id="R2W_0" index="0" speed="13.89" length="93.68" shape="93.68,121.60 0.00,121.60"/>
    </edge>
    <edge id="S1E1" from="S1" to="E1" priority="5" shape="120.00,100.00 125.18,100.68 130.00,102.68 134.14,105.86 137.32,110.00 139.32,114.82 140.00,120.00">
        <lane id="S1E1_0" index="0" speed="8.33" length="20.80" shape="126.41,99.46 130.81,101.28 135.28,104.72 138.72,109.19 140.54,113.59"/>
    </edge>
    <edge id="S2R" from="S" to="S1" priority="2">
        <lane id="S2R_0" index="0" speed="13.89" length="93.68" shape="121.60,0.00 121.60,93.68"/>
    </edge>
    <edge id="W1S1" from="W1" to="S1" priority="5" shape="100.00,120.00 100.68,114.82 102.68,110.00 105.86,105.86 110.00,102.68 114.82,100.68 120.00,100.00">
        <lane id="W1S1_0" index="0" speed="8.33" length="20.80" shape="99.46,113.59 101.28,109.19 104.72,104.72 109.19,101.28 113.59,99.46"/>
    </edge>
    <edge id="W2R" from="W" to="W1" priority="2">
        <lane id="W2R_0" index="0" speed="13.89" length="93.68" shape="0.00,118.40 93.68,118.40"/>
    </edge>

    <junction id="E" type="dead_end" x="240.00" y="120.00" incLanes="R2E_0" intLanes="" shape="240.00,120.00 240.00,116.80 240.00,120.00"/>
    <junction id="E1" type="priority" x="140.00" y="120.00" incLanes="E2R_0 S1E1_0" intLanes=":E1_0_0 :E1_1_0 :E1_2_0" shape="146.32,123.20 146.32,116.80 144.65,116.42 143.93,115.94 143.27,115.27 142.69,114.42 142.18,113.37 138.90,113.81 139.61,115.87 140.04,117.94 140.19,120.00 140.04,122.06 139.61,124.13 138.90,126.19 142.18,126.63 143.27,124.73 143.93,124.06 144.65,123.58 145.45,123.30">
        <request index="0" response="100" foes="100" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="001" cont="0"/>
    </junction>
    <junction id="N" type="dead_end" x="120.00" y="240.00" incLanes="R2N_0" intLanes="" shape="120.00,240.00 123.20,240.00 120.00,240.00"/>
    <junction id="N1" type="priority" x="120.00" y="140.00" incLanes="N2R_0 E1N1_0" intLanes=":N1_0_0 :N1_1_0 :N1_2_0" shape="116.80,146.32 123.20,146.32 123.58,144.65 124.06,143.93 124.73,143.27 125.58,142.69 126.63,142.18 126.19,138.90 124.13,139.61 122.06,140.04 120.00,140.19 117.94,140.04 115.87,139.61 113.81,138.90 113.37,142.18 115.27,143.27 115.94,143.93 116.42,144.65 116.70,145.45">
        <request index="0" response="100" foes="100" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="001" cont="0"/>
    </junction>
    <junction id="S" type="dead_end" x="120.00" y="0.00" incLanes="R2S_0" intLanes="" shape="120.00,0.00 116.80,0.00 120.00,0.00"/>
    <junction id="S1" type="priority" x="120.00" y="100.00" incLanes="S2R_0 W1S1_0" intLanes=":S1_0_0 :S1_1_0 :S1_2_0" shape="126.19,101.10 126.63,97.82 124.73,96.73 124.06,96.07 123.58,95.35 123.30,94.55 123.20,93.68 116.80,93.68 116.42,95.35 115.94,96.07 115.27,96.73 114.42,97.31 113.37,97.82 113.81,101.10 115.87,100.39 117.94,99.96 120.00,99.81 122.06,99.96 124.13,100.39">
        <request index="0" response="100" foes="100" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="001" cont="0"/>
    </junction>
    <junction id="W" type="dead_end" x="0.00" y="120.00" incLanes="R2W_0" intLanes="" shape="0.00,120.00 0.00,123.20 0.00,120.00"/>
    <junction id="W1" type="priority" x="100.00" y="120.00" incLanes="N1W1_0 W2R_0" intLanes=":W1_0_0 :W1_1_0 :W1_2_0" shape="97.82,126.63 101.10,126.19 100.39,124.13 99.96,122.06 99.81,120.00 99.96,117.94 100.39,115.87 101.10,113.81 97.82,113.37 96.73,115.27 96.07,115.94 95.35,116.42 94.55,116.70 93.68,116.80 93.68,123.20 95.35,123.58 96.07,124.06 96.73,124.73 97.31,125.58">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="100" cont="0"/>
        <request index="2" response="010" foes="010" cont="0"/>
    </junction>

    <connection from="E1N1" to="R2N" fromLane="0" toLane="0" via=":N1_1_0" dir="r" state="M"/>
    <connection from="E1N1" to="N1W1" fromLane="0" toLane="0" via=":N1_2_0" dir="s" state="M"/>
    <connection from="E2R" to="E1N1" fromLane="0" toLane="0" via=":E1_0_0" dir="r" state="m" visibility="9.00"/>
    <connection from="N1W1" to="R2W" fromLane="0" toLane="0" via=":W1_0_0" dir="r" state="M"/>
    <connection from="N1W1" to="W1S1" fromLane="0" toLane="0" via=":W1_1_0" dir="s" state="M"/>
    <connection from="N2R" to="N1W1" fromLane="0" toLane="0" via=":N1_0_0" dir="r" state="m" visibility="9.00"/>
    <connection from="S1E1" to="R2E" fromLane="0" toLane="0" via=":E1_1_0" dir="r" state="M"/>
    <connection from="S1E1" to="E1N1" fromLane="0" toLane="0" via=":E1_2_0" dir="s" state="M"/>
    <connection from="S2R" to="S1E1" fromLane="0" toLane="0" via=":S1_0_0" dir="r" state="m" visibility="9.00"/>
    <connection from="W1S1" to="R2S" fromLane="0" toLane="0" via=":S1_1_0" dir="r" state="M"/>
    <connection from="W1S1" to="S1E1" fromLane="0" toLane="0" via=":S1_2_0" dir="s" state="M"/>
    <connection from="W2R" to="W1S1" fromLane="0" toLane="0" via=":W1_2_0" dir="r" state="m" visibility="9.00"/>

    <connection from=":E1_0" to="E1N1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":E1_1" to="R2E" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":E1_2" to="E1N1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":N1_0" to="N1W1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":N1_1" to="R2N" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":N1_2" to="N1W1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":S1_0" to="S1E1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":S1_1" to="R2S" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":S1_2" to="S1E1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":W1_0" to="R2W" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":W1_1" to="W1S1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":W1_2" to="W1S1" fromLane="0" toLane="0" dir="r" state="M"/>

    <roundabout nodes="E1 N1 S1 W1" edges="E1N1 N1W1 S1E1 W1S1"/>

</net>
