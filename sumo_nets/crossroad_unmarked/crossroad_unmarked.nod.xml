<?xml version="1.0" encoding="UTF-8"?>
<!-- Four-arm crossroad without markings, modelled on inD Frankenberg: right before left
     (German "rechts vor links"), single lanes, 30 km/h residential streets. Junction centre C at
     (70, 70), arms 70 m long; the north arm is skewed by about 8 degrees. Right-hand traffic. -->
<nodes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/nodes_file.xsd">
    <node id="C" x="70.00" y="70.00" type="right_before_left"/>
    <node id="W" x="0.00" y="70.00" type="priority"/>
    <node id="E" x="140.00" y="70.00" type="priority"/>
    <node id="S" x="70.00" y="0.00" type="priority"/>
    <node id="N" x="80.00" y="140.00" type="priority"/>
</nodes>
