<?xml version="1.0"?>
<net version="1.20">
  <edge id="W2C" from="W" to="C">
    <lane id="W2C_0" shape="0,0 10,0"
</net>
