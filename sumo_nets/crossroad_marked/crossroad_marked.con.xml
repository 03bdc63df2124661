<?xml version="1.0" encoding="UTF-8"?>
<!-- Lane use: the single approach lane continues as lane 0 only (left turners change into the
     turn lane); lane 0 goes straight on or right, lane 1 turns left. -->
<connections xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/connections_file.xsd">
    <connection from="W2M" to="M2CW" fromLane="0" toLane="0"/>
    <connection from="E2M" to="M2CE" fromLane="0" toLane="0"/>
    <connection from="S2M" to="M2CS" fromLane="0" toLane="0"/>
    <connection from="N2M" to="M2CN" fromLane="0" toLane="0"/>
    <connection from="M2CW" to="C2E" fromLane="0" toLane="0"/>
    <connection from="M2CW" to="C2S" fromLane="0" toLane="0"/>
    <connection from="M2CW" to="C2N" fromLane="1" toLane="0"/>
    <connection from="M2CE" to="C2W" fromLane="0" toLane="0"/>
    <connection from="M2CE" to="C2N" fromLane="0" toLane="0"/>
    <connection from="M2CE" to="C2S" fromLane="1" toLane="0"/>
    <connection from="M2CS" to="C2N" fromLane="0" toLane="0"/>
    <connection from="M2CS" to="C2E" fromLane="0" toLane="0"/>
    <connection from="M2CS" to="C2W" fromLane="1" toLane="0"/>
    <connection from="M2CN" to="C2S" fromLane="0" toLane="0"/>
    <connection from="M2CN" to="C2W" fromLane="0" toLane="0"/>
    <connection from="M2CN" to="C2E" fromLane="1" toLane="0"/>
</connections>
