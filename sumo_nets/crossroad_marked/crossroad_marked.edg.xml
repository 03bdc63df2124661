<?xml version="1.0" encoding="UTF-8"?>
<!-- <arm>2M: single-lane approach, drawn 3.2 m to the right of the arm axis so that its lane
     runs straight on into lane 0 of M2C<arm>; M2C<arm>: two-lane approach (lane 1 = turn lane);
     C2<arm>: exit. Main road priority 3, minor road priority 1, all 50 km/h. -->
<edges xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/edges_file.xsd">
    <edge id="W2M" from="W" to="MW" numLanes="1" speed="13.89" priority="3" shape="0.00,86.80 55.00,86.80"/>
    <edge id="M2CW" from="MW" to="C" numLanes="2" speed="13.89" priority="3"/>
    <edge id="C2W" from="C" to="W" numLanes="1" speed="13.89" priority="3"/>
    <edge id="E2M" from="E" to="ME" numLanes="1" speed="13.89" priority="3" shape="180.00,93.20 125.00,93.20"/>
    <edge id="M2CE" from="ME" to="C" numLanes="2" speed="13.89" priority="3"/>
    <edge id="C2E" from="C" to="E" numLanes="1" speed="13.89" priority="3"/>
    <edge id="S2M" from="S" to="MS" numLanes="1" speed="13.89" priority="1" shape="93.20,0.00 93.20,55.00"/>
    <edge id="M2CS" from="MS" to="C" numLanes="2" speed="13.89" priority="1"/>
    <edge id="C2S" from="C" to="S" numLanes="1" speed="13.89" priority="1"/>
    <edge id="N2M" from="N" to="MN" numLanes="1" speed="13.89" priority="1" shape="86.80,180.00 86.80,125.00"/>
    <edge id="M2CN" from="MN" to="C" numLanes="2" speed="13.89" priority="1"/>
    <edge id="C2N" from="C" to="N" numLanes="1" speed="13.89" priority="1"/>
</edges>
