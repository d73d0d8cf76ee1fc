/* FMI 2.0 platform types (standard section 2.1.2), written for flm-fmu to match the
 * standard's C ABI exactly. Every importer and exporter must agree on these sizes. */
#ifndef FLM_FMI2_TYPES_PLATFORM_H
#define FLM_FMI2_TYPES_PLATFORM_H

#define fmi2TypesPlatform "default"

typedef void* fmi2Component;
typedef void* fmi2ComponentEnvironment;
typedef void* fmi2FMUstate;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef int fmi2Boolean;
typedef char fmi2Char;
typedef const fmi2Char* fmi2String;
typedef char fmi2Byte;

#define fmi2True 1
#define fmi2False 0

#endif
