<?xml version="1.0" encoding="UTF-8"?>
<!-- hand-written in the format of SUMO 1.28.0 lanechange-output -->
<lanechanges>
    <change id="east_south.0" type="car" time="8.00" from="M2C_0" to="M2C_1" dir="1" speed="12.00" pos="3.00" reason="strategic" leaderGap="None" leaderSecureGap="None" followerGap="None" followerSecureGap="None" origLeaderGap="None" origLeaderSecureGap="None" latGap="None"/>
</lanechanges>
