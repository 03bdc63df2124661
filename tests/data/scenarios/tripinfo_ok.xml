<?xml version="1.0" encoding="UTF-8"?>
<!-- hand-written in the format of SUMO 1.28.0 tripinfo-output with write-unfinished;
     edges of sumo_nets/t_junction -->
<tripinfos>
    <tripinfo id="west_east.0" depart="1.00" departLane="W2C_0" arrival="12.00" arrivalLane="C2E_0" waitingTime="0.00" vType="car"/>
    <tripinfo id="west_south.0" depart="2.00" departLane="W2C_0" arrival="14.00" arrivalLane="C2S_0" waitingTime="0.00" vType="car"/>
    <tripinfo id="east_south.0" depart="3.00" departLane="E2M_0" arrival="20.00" arrivalLane="C2S_0" waitingTime="4.00" vType="truck"/>
    <tripinfo id="south_west.0" depart="4.00" departLane="S2C_0" arrival="30.00" arrivalLane="C2W_0" waitingTime="6.00" vType="car"/>
    <tripinfo id="south_west.1" depart="5.00" departLane="S2C_0" arrival="-1.00" arrivalLane="" waitingTime="130.00" vType="car"/>
    <tripinfo id="east_west.0" depart="6.00" departLane="E2M_0" arrival="-1.00" arrivalLane="" waitingTime="2.00" vType="car"/>
</tripinfos>
