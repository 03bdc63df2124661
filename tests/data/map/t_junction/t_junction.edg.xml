<?xml version="1.0" encoding="UTF-8"?>
<edges xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/edges_file.xsd">
    <edge id="W2C" from="W" to="C" numLanes="1" speed="13.89" priority="3"/>
    <edge id="C2E" from="C" to="E" numLanes="1" speed="13.89" priority="3"/>
    <!-- one lane for 70 m, then a straight lane (0) and a left-turn lane (1) on edge E2C.-30 -->
    <edge id="E2C" from="E" to="C" numLanes="1" speed="13.89" priority="3">
        <split pos="-30" lanes="0 1"/>
    </edge>
    <edge id="C2W" from="C" to="W" numLanes="1" speed="13.89" priority="3"/>
    <edge id="S2C" from="S" to="C" numLanes="1" speed="11.11" priority="1"/>
    <edge id="C2S" from="C" to="S" numLanes="1" speed="11.11" priority="1"/>
</edges>
