<?xml version="1.0" encoding="UTF-8"?>
<!-- A small T-junction: a main road west-east with a side road joining from the south. -->
<nodes>
    <node id="C" x="0.0" y="0.0" type="priority"/>
    <node id="W" x="-150.0" y="0.0"/>
    <node id="E" x="150.0" y="0.0"/>
    <node id="S" x="0.0" y="-150.0"/>
</nodes>
