<?xml version="1.0" encoding="UTF-8"?>
<!-- Four-arm roundabout modelled on rounD Neuweiler: single-lane ring (lane centre radius
     20 m) around centre (100, 100), driven counter-clockwise (right-hand traffic), arms 100 m
     from the centre. Each arm meets the ring at two nodes, 40 degrees apart: X<arm> where
     traffic leaves the ring and N<arm> where it enters (a splitter island between them). -->
<nodes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/nodes_file.xsd">
    <node id="E" x="200.00" y="100.00" type="priority"/>
    <node id="N" x="100.00" y="200.00" type="priority"/>
    <node id="W" x="0.00" y="100.00" type="priority"/>
    <node id="S" x="100.00" y="0.00" type="priority"/>
    <node id="XE" x="117.29" y="93.71" type="priority"/>
    <node id="NE" x="117.29" y="106.29" type="priority"/>
    <node id="XN" x="106.29" y="117.29" type="priority"/>
    <node id="NN" x="93.71" y="117.29" type="priority"/>
    <node id="XW" x="82.71" y="106.29" type="priority"/>
    <node id="NW" x="82.71" y="93.71" type="priority"/>
    <node id="XS" x="93.71" y="82.71" type="priority"/>
    <node id="NS" x="106.29" y="82.71" type="priority"/>
</nodes>
