<?xml version="1.0" encoding="UTF-8"?>
<!-- T-junction: priority road W-E, minor road from the south; the approach from the east gets a
     left-turn lane (split 30 m before the junction). -->
<nodes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/nodes_file.xsd">
    <node id="C" x="0.00" y="0.00" type="priority"/>
    <node id="W" x="-100.00" y="0.00" type="priority"/>
    <node id="E" x="100.00" y="0.00" type="priority"/>
    <node id="S" x="0.00" y="-100.00" type="priority"/>
</nodes>
