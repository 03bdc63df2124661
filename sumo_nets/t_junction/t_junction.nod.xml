<?xml version="1.0" encoding="UTF-8"?>
<!-- T-junction modelled on inD Heckstrasse: a priority main road (west-east) with a
     left-turn lane on the eastern approach into a side road to the south. Right-hand traffic.
     Junction centre C at (80, 80); arms 80 m long; the turn lane opens at M, 40 m east of C. -->
<nodes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/nodes_file.xsd">
    <node id="C" x="80.0" y="80.0" type="priority"/>
    <node id="W" x="0.0" y="80.0" type="priority"/>
    <node id="E" x="160.0" y="80.0" type="priority"/>
    <node id="M" x="120.0" y="80.0" type="priority"/>
    <node id="S" x="80.0" y="0.0" type="priority"/>
</nodes>
