<?xml version="1.0" encoding="UTF-8"?>
<!-- Where the turn lane opens (M), the single lane continues as the through lane only, so
     left turners change into the turn lane (M2C_1) on the last 40 m. -->
<connections xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/connections_file.xsd">
    <connection from="E2M" to="M2C" fromLane="0" toLane="0"/>
    <connection from="M2C" to="C2W" fromLane="0" toLane="0"/>
    <connection from="M2C" to="C2S" fromLane="1" toLane="0"/>
    <connection from="W2C" to="C2E" fromLane="0" toLane="0"/>
    <connection from="W2C" to="C2S" fromLane="0" toLane="0"/>
    <connection from="S2C" to="C2E" fromLane="0" toLane="0"/>
    <connection from="S2C" to="C2W" fromLane="0" toLane="0"/>
</connections>
