<?xml version="1.0" encoding="UTF-8"?>
<!-- Four-arm roundabout (ring radius 20 m, counter-clockwise for right-hand traffic), declared explicitly. -->
<nodes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/nodes_file.xsd">
  <node id="E1" x="20.00" y="0.00" type="priority"/>
  <node id="N1" x="0.00" y="20.00" type="priority"/>
  <node id="W1" x="-20.00" y="0.00" type="priority"/>
  <node id="S1" x="0.00" y="-20.00" type="priority"/>
  <node id="E" x="120.00" y="0.00" type="priority"/>
  <node id="N" x="0.00" y="120.00" type="priority"/>
  <node id="W" x="-120.00" y="0.00" type="priority"/>
  <node id="S" x="0.00" y="-120.00" type="priority"/>
</nodes>
