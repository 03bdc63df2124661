<?xml version="1.0" encoding="UTF-8"?>
<!-- Four-way crossroad with a traffic light; every approach has a straight/right lane (0) and a
     left-turn lane (1), every exit one lane. -->
<nodes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/nodes_file.xsd">
    <node id="C" x="0.00" y="0.00" type="traffic_light"/>
    <node id="W" x="-100.00" y="0.00" type="priority"/>
    <node id="E" x="100.00" y="0.00" type="priority"/>
    <node id="S" x="0.00" y="-100.00" type="priority"/>
    <node id="N" x="0.00" y="100.00" type="priority"/>
</nodes>
