<?xml version="1.0" encoding="UTF-8"?>
<edges xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/edges_file.xsd">
    <!-- W2C: a solid line between its lanes for passenger cars (only emergency vehicles may cross) -->
    <edge id="W2C" from="W" to="C" numLanes="2" speed="13.89">
        <lane index="0" changeLeft="emergency"/>
        <lane index="1" changeRight="emergency authority"/>
    </edge>
    <edge id="C2W" from="C" to="W" numLanes="1" speed="13.89"/>
    <edge id="E2C" from="E" to="C" numLanes="2" speed="13.89"/>
    <edge id="C2E" from="C" to="E" numLanes="1" speed="13.89"/>
    <edge id="S2C" from="S" to="C" numLanes="2" speed="13.89"/>
    <edge id="C2S" from="C" to="S" numLanes="1" speed="13.89"/>
    <edge id="N2C" from="N" to="C" numLanes="2" speed="13.89"/>
    <!-- a wider exit lane -->
    <edge id="C2N" from="C" to="N" numLanes="1" speed="13.89" width="3.50"/>
</edges>
