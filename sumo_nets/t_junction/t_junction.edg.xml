<?xml version="1.0" encoding="UTF-8"?>
<!-- Main road W-C-E (priority 2, 50 km/h), side road S-C (priority 1, 40 km/h).
     The eastern approach widens at M to two lanes: M2C lane 0 goes straight on, lane 1 is the
     left-turn lane into the side road. The westbound carriageway (E2M, M2C lane 0, C2W) keeps
     one straight line 3.2 m north of the eastbound lane; the turn lane fills the median. -->
<edges xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/edges_file.xsd">
    <edge id="W2C" from="W" to="C" numLanes="1" speed="13.89" priority="2"/>
    <edge id="C2W" from="C" to="W" numLanes="1" speed="13.89" priority="2" shape="80.0,83.2 0.0,83.2"/>
    <edge id="E2M" from="E" to="M" numLanes="1" speed="13.89" priority="2" shape="160.0,83.2 120.0,83.2"/>
    <edge id="M2C" from="M" to="C" numLanes="2" speed="13.89" priority="2"/>
    <edge id="C2E" from="C" to="E" numLanes="1" speed="13.89" priority="2"/>
    <edge id="S2C" from="S" to="C" numLanes="1" speed="11.11" priority="1"/>
    <edge id="C2S" from="C" to="S" numLanes="1" speed="11.11" priority="1"/>
</edges>
