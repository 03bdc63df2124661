<?xml version="1.0" encoding="UTF-8"?>
<tripinfos>
    <tripinfo id="a" depart="1.00" departLane="W2C_0" arrival="12.00" arrivalLane="C2E_0" waitingTime="0.00"/>
    <tripinfo id="b" depart="1.00" departLane="W2C_0" arrival="12.00" arrivalLane="C2E_0" waitingTime="NaN"/>
</tripinfos>
