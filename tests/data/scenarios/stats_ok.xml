<?xml version="1.0" encoding="UTF-8"?>
<!-- hand-written in the format of SUMO 1.28.0 statistic-output -->
<statistics>
    <performance clockBegin="0.00" clockEnd="0.20" clockDuration="0.20" traciDuration="0.00" realTimeFactor="1500.00" vehicleUpdatesPerSecond="90000.00" personUpdatesPerSecond="0.00" begin="0.00" end="300.00" duration="300.00"/>
    <vehicles loaded="9" inserted="6" running="2" waiting="3"/>
    <teleports total="1" jam="1" yield="0" wrongLane="0"/>
    <safety collisions="2" emergencyStops="1" emergencyBraking="4"/>
</statistics>
