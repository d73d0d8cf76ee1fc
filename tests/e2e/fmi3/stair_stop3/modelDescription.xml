<?xml version="1.0" encoding="UTF-8"?>
<!-- Hand-written: the FMI 3.0 twin of the fixture stair_stop (stair_stop3.c); it asks to stop at
     t = stop_at with terminateSimulation = true. -->
<fmiModelDescription fmiVersion="3.0" modelName="StairStop3" instantiationToken="{3b3f0e92-41d5-4c8a-b6e0-57a1257a1209}"
    description="counts seconds; asks to stop at t = stop_at" generationTool="hand" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="stair_stop3" canHandleVariableCommunicationStepSize="true" hasEventMode="false"/>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.2"/>
  <ModelVariables>
    <Float64 name="time" valueReference="7" causality="independent" variability="continuous"/>
    <Int32 name="counter" valueReference="1" causality="output" variability="discrete" description="whole seconds elapsed"/>
    <Float64 name="time_reached" valueReference="2" causality="output" variability="continuous" description="the end of the last step"/>
    <Float64 name="stop_at" valueReference="3" causality="parameter" variability="fixed" start="9" description="the time at which the model asks to stop"/>
    <Boolean name="terminate" valueReference="4" causality="parameter" variability="fixed" start="true" description="true: terminateSimulation; false: fmi3Discard"/>
    <String name="label" valueReference="5" causality="parameter" variability="fixed"><Start value="stairs"/></String>
    <String name="label_out" valueReference="6" causality="output" variability="discrete"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="1" dependencies=""/>
    <Output valueReference="2" dependencies=""/>
    <Output valueReference="6" dependencies=""/>
    <InitialUnknown valueReference="1" dependencies=""/>
    <InitialUnknown valueReference="2" dependencies=""/>
    <InitialUnknown valueReference="6" dependencies=""/>
  </ModelStructure>
</fmiModelDescription>
