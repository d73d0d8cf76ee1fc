<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="flm_step" guid="{75484ffd-6aea-c4db-c292-71154cf50574}" description="Step reference r(t) for the paper's runs" author="flm-fmu" version="0.1.0" generationTool="flm-fmu 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="flm_step" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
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
  <DefaultExperiment startTime="0" stopTime="5" stepSize="1e-04"/>
  <ModelVariables>
    <ScalarVariable name="r_initial" valueReference="0" description="Value before the step" causality="parameter" variability="fixed">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="r_final" valueReference="1" description="Value from t_step on" causality="parameter" variability="fixed">
      <Real unit="rad" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="t_step" valueReference="2" description="Time of the step" causality="parameter" variability="fixed">
      <Real unit="s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="r" valueReference="3" description="Reference" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="4" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="4"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
