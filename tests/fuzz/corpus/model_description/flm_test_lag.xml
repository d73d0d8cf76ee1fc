<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="flm_test_lag" guid="{6e9cec0f-977a-efbb-0d14-5de90eb5c468}" description="First-order lag T y' = K u - y: the flm-fmu framework's test model" author="flm-fmu" version="0.1.0" generationTool="flm-fmu 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="flm_test_lag" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Warnings"/>
    <Category name="logStatusError" description="Errors (always logged)"/>
    <Category name="logStatusFatal" description="Fatal errors (always logged)"/>
    <Category name="logCalls" description="Every fmi2 function call"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="T" valueReference="0" description="Time constant" causality="parameter" variability="fixed">
      <Real unit="s" min="1e-09" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="K" valueReference="1" description="Static gain (tunable during the simulation)" causality="parameter" variability="tunable">
      <Real start="1"/>
    </ScalarVariable>
    <ScalarVariable name="y_0" valueReference="2" description="Initial output" causality="parameter" variability="fixed">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="substeps" valueReference="3" description="Exact sub-steps per communication step" causality="parameter" variability="fixed">
      <Integer min="1" max="1000" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="exact" valueReference="4" description="true: exact exponential update; false: explicit Euler sub-steps" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="label" valueReference="5" description="Free text, echoed in log messages (may contain &lt;, &amp; and %)" causality="parameter" variability="fixed">
      <String start="lag &lt;&amp;&gt;"/>
    </ScalarVariable>
    <ScalarVariable name="pole" valueReference="6" description="Pole of the lag, -1/T" causality="calculatedParameter" variability="fixed">
      <Real unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="u" valueReference="7" description="Input" causality="input" variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="y" valueReference="8" description="Lag output (no direct feedthrough)" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="e" valueReference="9" description="u - y (direct feedthrough from u)" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies="8"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="7"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
