<?xml version="1.0" encoding="UTF-8"?>
<!-- Left-hand-traffic crossroad (priority E-W), two lanes each way and sidewalks with crossings. -->
<nodes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/nodes_file.xsd">
    <node id="C" x="500.00" y="200.00" type="priority"/>
    <node id="W" x="420.00" y="200.00" type="priority"/>
    <node id="E" x="580.00" y="200.00" type="priority"/>
    <node id="S" x="500.00" y="120.00" type="priority"/>
    <node id="N" x="500.00" y="280.00" type="priority"/>
</nodes>
