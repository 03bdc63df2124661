<?xml version="1.0" encoding="UTF-8"?>
<edges xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/edges_file.xsd">
  <edge id="E1N1" from="E1" to="N1" numLanes="1" speed="8.33" priority="5" shape="20.00,0.00 19.32,5.18 17.32,10.00 14.14,14.14 10.00,17.32 5.18,19.32 0.00,20.00"/>
  <edge id="N1W1" from="N1" to="W1" numLanes="1" speed="8.33" priority="5" shape="0.00,20.00 -5.18,19.32 -10.00,17.32 -14.14,14.14 -17.32,10.00 -19.32,5.18 -20.00,0.00"/>
  <edge id="W1S1" from="W1" to="S1" numLanes="1" speed="8.33" priority="5" shape="-20.00,0.00 -19.32,-5.18 -17.32,-10.00 -14.14,-14.14 -10.00,-17.32 -5.18,-19.32 -0.00,-20.00"/>
  <edge id="S1E1" from="S1" to="E1" numLanes="1" speed="8.33" priority="5" shape="-0.00,-20.00 5.18,-19.32 10.00,-17.32 14.14,-14.14 17.32,-10.00 19.32,-5.18 20.00,-0.00"/>
  <edge id="E2R" from="E" to="E1" numLanes="1" speed="13.89" priority="2"/>
  <edge id="R2E" from="E1" to="E" numLanes="1" speed="13.89" priority="2"/>
  <edge id="N2R" from="N" to="N1" numLanes="1" speed="13.89" priority="2"/>
  <edge id="R2N" from="N1" to="N" numLanes="1" speed="13.89" priority="2"/>
  <edge id="W2R" from="W" to="W1" numLanes="1" speed="13.89" priority="2"/>
  <edge id="R2W" from="W1" to="W" numLanes="1" speed="13.89" priority="2"/>
  <edge id="S2R" from="S" to="S1" numLanes="1" speed="13.89" priority="2"/>
  <edge id="R2S" from="S1" to="S" numLanes="1" speed="13.89" priority="2"/>
  <roundabout nodes="E1 N1 W1 S1" edges="E1N1 N1W1 W1S1 S1E1"/>
</edges>
