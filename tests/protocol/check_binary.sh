#!/usr/bin/env bash
# Checks one FMU binary: it exports exactly the 34 FMI 2.0 functions and the 64 FMI 3.0 functions
# below (the standards' common and co-simulation functions; FMI 3.0's Model Exchange and Scheduled
# Execution specific functions are not exported) and nothing else, and it needs nothing beyond
# the C runtime (no SUNDIALS, libxml2 or libstdc++: those are linked statically or not at all).
set -euo pipefail
so=$1

fmi2="GetTypesPlatform GetVersion SetDebugLogging Instantiate FreeInstance SetupExperiment
EnterInitializationMode ExitInitializationMode Terminate Reset GetReal GetInteger GetBoolean GetString
SetReal SetInteger SetBoolean SetString GetFMUstate SetFMUstate FreeFMUstate SerializedFMUstateSize
SerializeFMUstate DeSerializeFMUstate GetDirectionalDerivative SetRealInputDerivatives
GetRealOutputDerivatives DoStep CancelStep GetStatus GetRealStatus GetIntegerStatus GetBooleanStatus
GetStringStatus"
fmi3="GetVersion SetDebugLogging InstantiateModelExchange InstantiateCoSimulation
InstantiateScheduledExecution FreeInstance EnterInitializationMode ExitInitializationMode EnterEventMode
Terminate Reset GetFloat32 GetFloat64 GetInt8 GetUInt8 GetInt16 GetUInt16 GetInt32 GetUInt32 GetInt64
GetUInt64 GetBoolean GetString GetBinary GetClock SetFloat32 SetFloat64 SetInt8 SetUInt8 SetInt16
SetUInt16 SetInt32 SetUInt32 SetInt64 SetUInt64 SetBoolean SetString SetBinary SetClock
GetNumberOfVariableDependencies GetVariableDependencies GetFMUState SetFMUState FreeFMUState
SerializedFMUStateSize SerializeFMUState DeserializeFMUState GetDirectionalDerivative
GetAdjointDerivative EnterConfigurationMode ExitConfigurationMode GetIntervalDecimal GetIntervalFraction
GetShiftDecimal GetShiftFraction SetIntervalDecimal SetIntervalFraction SetShiftDecimal SetShiftFraction
EvaluateDiscreteStates UpdateDiscreteStates EnterStepMode GetOutputDerivatives DoStep"

expected=$( (for f in $fmi2; do echo "fmi2$f"; done; for f in $fmi3; do echo "fmi3$f"; done) | sort)
[ "$(wc -l <<<"$expected")" -eq 98 ] || { echo "FAIL: the expected lists hold $(wc -l <<<"$expected") names, not 34 + 64"; exit 1; }
exported=$(nm -D --defined-only "$so" | awk '{print $3}' | sort)
if [ "$exported" != "$expected" ]; then
  echo "FAIL: $so does not export exactly the 34 fmi2 and 64 fmi3 functions:"
  diff <(echo "$expected") <(echo "$exported") | sed -n 's/^</  missing: /p; s/^>/  extra:   /p'
  exit 1
fi
needed=$(readelf -d "$so" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p')
for lib in $needed; do
  case "$lib" in
    libc.so.6|libm.so.6|libpthread.so.0|libdl.so.2|ld-linux-x86-64.so.2) ;;
    *) echo "FAIL: $so needs $lib"; exit 1 ;;
  esac
done
echo "ok: $so exports exactly 34 fmi2 and 64 fmi3 functions and needs only: $(echo $needed)"
