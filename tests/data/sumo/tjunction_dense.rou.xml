<?xml version="1.0" encoding="UTF-8"?>
<!-- Dense random demand for the T-junction (benchmark): every movement, binomial insertion (seed-dependent). -->
<routes>
    <vType id="car" vClass="passenger" length="4.5" width="1.8" sigma="0.5" speedDev="0.1"/>
    <vType id="truck" vClass="truck" length="9.0" width="2.4" sigma="0.5" speedDev="0.05" maxSpeed="25"/>
    <route id="W_E" edges="W2C C2E"/>
    <route id="W_S" edges="W2C C2S"/>
    <route id="E_W" edges="E2C C2W"/>
    <route id="E_S" edges="E2C C2S"/>
    <route id="S_E" edges="S2C C2E"/>
    <route id="S_W" edges="S2C C2W"/>
    <flow id="we" type="car" route="W_E" begin="0" end="600" probability="0.22" departSpeed="max"/>
    <flow id="ws" type="car" route="W_S" begin="0" end="600" probability="0.09" departSpeed="max"/>
    <flow id="ew" type="car" route="E_W" begin="0" end="600" probability="0.22" departSpeed="max"/>
    <flow id="es" type="car" route="E_S" begin="0" end="600" probability="0.09" departSpeed="max"/>
    <flow id="se" type="car" route="S_E" begin="0" end="600" probability="0.09" departSpeed="max"/>
    <flow id="sw" type="car" route="S_W" begin="0" end="600" probability="0.09" departSpeed="max"/>
    <flow id="trucks" type="truck" route="W_E" begin="0" end="600" probability="0.03" departSpeed="max"/>
</routes>
