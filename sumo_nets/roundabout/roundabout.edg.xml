<?xml version="1.0" encoding="UTF-8"?>
<!-- <arm>2R: entry, R2<arm>: exit (50 km/h); R_<a>_<b>: ring arcs (30 km/h, polylines every
     5 degrees). The ring is declared explicitly with <roundabout> (netconvert does not guess
     polygonal rings reliably), which gives the ring priority over the entries. -->
<edges xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/edges_file.xsd">
    <edge id="E2R" from="E" to="NE" numLanes="1" speed="13.89" priority="1"/>
    <edge id="R2E" from="XE" to="E" numLanes="1" speed="13.89" priority="1"/>
    <edge id="N2R" from="N" to="NN" numLanes="1" speed="13.89" priority="1"/>
    <edge id="R2N" from="XN" to="N" numLanes="1" speed="13.89" priority="1"/>
    <edge id="W2R" from="W" to="NW" numLanes="1" speed="13.89" priority="1"/>
    <edge id="R2W" from="XW" to="W" numLanes="1" speed="13.89" priority="1"/>
    <edge id="S2R" from="S" to="NS" numLanes="1" speed="13.89" priority="1"/>
    <edge id="R2S" from="XS" to="S" numLanes="1" speed="13.89" priority="1"/>
    <edge id="R_XE_NE" from="XE" to="NE" numLanes="1" speed="8.33" priority="2" shape="117.29,93.71 117.77,95.24 118.12,96.80 118.33,98.40 118.40,100.00 118.33,101.60 118.12,103.20 117.77,104.76 117.29,106.29"/>
    <edge id="R_NE_XN" from="NE" to="XN" numLanes="1" speed="8.33" priority="2" shape="117.29,106.29 116.68,107.78 115.93,109.20 115.07,110.55 114.10,111.83 113.01,113.01 111.83,114.10 110.55,115.07 109.20,115.93 107.78,116.68 106.29,117.29"/>
    <edge id="R_XN_NN" from="XN" to="NN" numLanes="1" speed="8.33" priority="2" shape="106.29,117.29 104.76,117.77 103.20,118.12 101.60,118.33 100.00,118.40 98.40,118.33 96.80,118.12 95.24,117.77 93.71,117.29"/>
    <edge id="R_NN_XW" from="NN" to="XW" numLanes="1" speed="8.33" priority="2" shape="93.71,117.29 92.22,116.68 90.80,115.93 89.45,115.07 88.17,114.10 86.99,113.01 85.90,111.83 84.93,110.55 84.07,109.20 83.32,107.78 82.71,106.29"/>
    <edge id="R_XW_NW" from="XW" to="NW" numLanes="1" speed="8.33" priority="2" shape="82.71,106.29 82.23,104.76 81.88,103.20 81.67,101.60 81.60,100.00 81.67,98.40 81.88,96.80 82.23,95.24 82.71,93.71"/>
    <edge id="R_NW_XS" from="NW" to="XS" numLanes="1" speed="8.33" priority="2" shape="82.71,93.71 83.32,92.22 84.07,90.80 84.93,89.45 85.90,88.17 86.99,86.99 88.17,85.90 89.45,84.93 90.80,84.07 92.22,83.32 93.71,82.71"/>
    <edge id="R_XS_NS" from="XS" to="NS" numLanes="1" speed="8.33" priority="2" shape="93.71,82.71 95.24,82.23 96.80,81.88 98.40,81.67 100.00,81.60 101.60,81.67 103.20,81.88 104.76,82.23 106.29,82.71"/>
    <edge id="R_NS_XE" from="NS" to="XE" numLanes="1" speed="8.33" priority="2" shape="106.29,82.71 107.78,83.32 109.20,84.07 110.55,84.93 111.83,85.90 113.01,86.99 114.10,88.17 115.07,89.45 115.93,90.80 116.68,92.22 117.29,93.71"/>
    <roundabout nodes="XE NE XN NN XW NW XS NS" edges="R_XE_NE R_NE_XN R_XN_NN R_NN_XW R_XW_NW R_NW_XS R_XS_NS R_NS_XE"/>
</edges>
