<?xml version="1.0" encoding="UTF-8"?>
<!-- Four-arm crossroad with marked turn lanes, modelled on inD Bendplatz: priority main road
     W-E, minor road S-N, junction centre C at (90, 90), arms 90 m long. Each approach widens at
     M<arm>, 35 m before C, to two lanes (lane 0 straight on and right, lane 1 left-turn lane);
     exits are single lanes. Right-hand traffic, no signals. -->
<nodes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/nodes_file.xsd">
    <node id="C" x="90.00" y="90.00" type="priority"/>
    <node id="W" x="0.00" y="90.00" type="priority"/>
    <node id="MW" x="55.00" y="90.00" type="priority"/>
    <node id="E" x="180.00" y="90.00" type="priority"/>
    <node id="ME" x="125.00" y="90.00" type="priority"/>
    <node id="S" x="90.00" y="0.00" type="priority"/>
    <node id="MS" x="90.00" y="55.00" type="priority"/>
    <node id="N" x="90.00" y="180.00" type="priority"/>
    <node id="MN" x="90.00" y="125.00" type="priority"/>
</nodes>
