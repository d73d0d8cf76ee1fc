// flm-cosim on the foreign-style FMI 3.0 fixtures of tests/fixtures/fmi3: what the master must
// refuse (clocks, which need event mode; Scheduled Execution, which needs a scheduler) is refused by
// info, simulate and run with exit 3 and "<file>:<line>: <feature>", and nothing is written; Float32
// and every integer width (types3) are set, read and recorded exactly, and connected to Real and
// Integer connectors with a range check; arrays (arrays3) are recorded, set and connected per element.

#include <algorithm>
#include <tuple>

#include "../master/cli_support.hpp"

namespace fs = std::filesystem;
using namespace flm::master;
using namespace flm::master::test;

namespace {

std::string fixture3(const std::string& id) {
    return FLM_FMI3_FIXTURE_DIR "/" + id + ".fmu";
}
// The same, quoted for the shell.
std::string quoted3(const std::string& id) {
    std::string out = "'"; // appended: GCC 12 warns falsely on "literal" + std::string&& at -O3
    out.append(fixture3(id)).append("'");
    return out;
}

class fmi3_import : public cli {
protected:
    // A one-component system around a copy of fixture `id` beside it.
    std::string system_of(const std::string& id) {
        fs::copy_file(fixture3(id), path(id + ".fmu"), fs::copy_options::overwrite_existing);
        const std::string name = id + ".ssd";
        write_file(path(name), R"(<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription version="1.0" name="one"
    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon">
  <ssd:System name="one">
    <ssd:Elements>
      <ssd:Component name="c" source=")" +
                                   id + R"(.fmu"/>
    </ssd:Elements>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="1"/>
</ssd:SystemStructureDescription>
)");
        return name;
    }
    // The names in the test folder (the harness's stdout/stderr files are gone after run()).
    std::vector<std::string> listing() const {
        std::vector<std::string> names;
        for (const auto& e : fs::directory_iterator(dir_.path()))
            names.push_back(e.path().filename().string());
        std::sort(names.begin(), names.end());
        return names;
    }
    // info, simulate and run each refuse fixture `id` with exit 3 and `message` (the file and line
    // included), and simulate and run write no output file.
    void expect_refused(const std::string& id, const std::string& message) {
        const std::string ssd = system_of(id);
        const auto before = listing();
        for (const std::string& command :
             {"info " + quoted3(id), "simulate " + quoted3(id) + " --output-file out.csv",
              "simulate " + quoted3(id) + " --isolate --output-file out.csv",
              "run " + ssd + " --output-file out.csv"}) {
            SCOPED_TRACE(command);
            const auto r = run(command);
            EXPECT_EQ(r.code, 3) << r.err;
            EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
            EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err; // that error alone
            EXPECT_EQ(r.out, "");
            EXPECT_EQ(listing(), before); // no out.csv, no partial file
        }
    }
};

TEST_F(fmi3_import, refuses_a_clocked_fmu) {
    // <Clock name="tick"> is on line 10 of its modelDescription.xml.
    expect_refused("clocked3",
                   "clocked3.fmu/modelDescription.xml:10: FMI 3.0 Clock variables (event mode) are not "
                   "supported by flm-cosim yet");
}

TEST_F(fmi3_import, refuses_a_scheduled_execution_only_fmu) {
    // <ScheduledExecution> is on line 6.
    expect_refused("scheduled3",
                   "scheduled3.fmu/modelDescription.xml:6: no <CoSimulation> element: an FMI 3.0 Scheduled "
                   "Execution FMU (model partitions activated by clocks); flm-cosim imports FMI 3.0 "
                   "Co-Simulation only");
}

// types3's outputs in CSV order, and --set options that give its inputs `values` (same order).
const std::vector<std::string> widths = {"f32", "i8", "u8", "i16", "u16", "i32", "u32", "i64", "u64"};

std::string set_inputs(const std::vector<std::string>& values) {
    std::string out;
    for (std::size_t k = 0; k < widths.size(); ++k)
        out += " --set " + widths[k] + "_in=" + values[k];
    return out;
}

std::string types3_csv(const std::string& row) {
    return "time,f32_out,i8_out,u8_out,i16_out,u16_out,i32_out,u32_out,i64_out,u64_out\n0," + row + "\n0.1," +
           row + "\n";
}

TEST_F(fmi3_import, records_float32_and_every_integer_width_exactly) {
    const std::string types3 = quoted3("types3");
    // The start values of modelDescription.xml, through fmi3Get<T> of each type.
    const auto starts = run("simulate " + types3 + " --stop-time 0.1 --output-file s.csv");
    ASSERT_EQ(starts.code, 0) << starts.err;
    EXPECT_EQ(read_file(path("s.csv")), types3_csv("1.5,-8,8,-16,16,-32,32,-64,64"));
    // The extremes, through fmi3Set<T> and back: FLT_MAX and the types' minima, then the smallest
    // subnormal float and the maxima. A Float32 is the shortest text that reads back as the same
    // float (3.4028235e+38, not the double 3.4028234663852886e+38); 64-bit integers beyond 2^53
    // are exact.
    const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
        {{"3.4028234663852886e38", "-128", "0", "-32768", "0", "-2147483648", "0", "-9223372036854775808",
          "0"},
         "3.4028235e+38,-128,0,-32768,0,-2147483648,0,-9223372036854775808,0"},
        {{"1.4e-45", "127", "255", "32767", "65535", "2147483647", "4294967295", "9223372036854775807",
          "18446744073709551615"},
         "1e-45,127,255,32767,65535,2147483647,4294967295,9223372036854775807,18446744073709551615"},
        {{"0.1", "0", "1", "0", "1", "0", "1", "-9007199254740993", "9007199254740993"},
         "0.1,0,1,0,1,0,1,-9007199254740993,9007199254740993"},
    };
    for (const auto& [values, row] : cases)
        for (const char* isolate : {"", " --isolate"}) {
            SCOPED_TRACE(row + isolate);
            const auto r = run("simulate " + types3 + set_inputs(values) + isolate +
                               " --stop-time 0.1 --output-file x.csv");
            ASSERT_EQ(r.code, 0) << r.err;
            EXPECT_EQ(read_file(path("x.csv")), types3_csv(row));
        }
    // info names each type as FMI 3.0 does.
    const auto info = run("info " + types3);
    ASSERT_EQ(info.code, 0) << info.err;
    for (const char* type : {" Float32 ", " Int8 ", " UInt8 ", " Int16 ", " UInt16 ", " Int32 ", " UInt32 ",
                             " Int64 ", " UInt64 "})
        EXPECT_NE(info.out.find(type), std::string::npos) << type << " not in:\n" << info.out;
}

TEST_F(fmi3_import, a_non_finite_float32_output_stops_the_run_as_a_float64_one_does) {
    const auto r =
        run("simulate " + quoted3("types3") + " --set f32_in=-inf --stop-time 0.1 --output-file x.csv");
    EXPECT_EQ(r.code, 4) << r.err;
    EXPECT_NE(r.err.find("types3.f32_out = -inf: a non-finite value"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(path("x.csv")));
}

TEST_F(fmi3_import, set_refuses_a_value_outside_the_types_range) {
    const std::string types3 = quoted3("types3");
    for (const auto& [set, message] : std::vector<std::pair<std::string, std::string>>{
             {"i8_in=-129", "--set i8_in: '-129' is outside the range of Int8 [-128, 127]"},
             {"u8_in=256", "--set u8_in: '256' is outside the range of UInt8 [0, 255]"},
             {"u16_in=-1", "--set u16_in: '-1' is outside the range of UInt16 [0, 65535]"},
             {"u32_in=4294967296",
              "--set u32_in: '4294967296' is outside the range of UInt32 [0, 4294967295]"},
             {"i64_in=9223372036854775808",
              "--set i64_in: '9223372036854775808' is outside the range of Int64"},
             {"u64_in=18446744073709551616", "--set u64_in: '18446744073709551616' is not an integer"},
             {"u64_in=1.5", "--set u64_in: '1.5' is not an integer"},
             {"f32_in=1e39", "--set f32_in: '1e39' is outside the range of Float32"}}) {
        SCOPED_TRACE(set);
        std::string command = "simulate "; // appended: GCC 12 warns falsely on "literal" + std::string&&
        command.append(types3).append(" --set ").append(set).append(" --output-file x.csv");
        const auto r = run(command);
        EXPECT_EQ(r.code, 2) << r.err;
        EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(path("x.csv")));
    }
}

TEST_F(fmi3_import, records_binary_values_as_lowercase_hexadecimal) {
    const std::string binary3 = quoted3("binary3");
    // The start value 00FF10 reversed; the empty output is an empty field.
    for (const char* isolate : {"", " --isolate"}) {
        SCOPED_TRACE(isolate);
        const auto r = run("simulate " + binary3 + isolate + " --stop-time 0.1 --output-file b.csv");
        ASSERT_EQ(r.code, 0) << r.err;
        EXPECT_EQ(read_file(path("b.csv")), "time,data_out,nothing\n0,10ff00,\n0.1,10ff00,\n");
    }
    // --set takes hexadecimal in either case, through fmi3SetBinary; no bytes is an empty value.
    const auto set =
        run("simulate " + binary3 + " --set data_in=DEADbeef01 --stop-time 0.1 --output-file s.csv");
    ASSERT_EQ(set.code, 0) << set.err;
    EXPECT_EQ(read_file(path("s.csv")), "time,data_out,nothing\n0,01efbeadde,\n0.1,01efbeadde,\n");
    const auto empty = run("simulate " + binary3 + " --set data_in= --stop-time 0.1 --output-file e.csv");
    ASSERT_EQ(empty.code, 0) << empty.err;
    EXPECT_EQ(read_file(path("e.csv")), "time,data_out,nothing\n0,,\n0.1,,\n");
    const auto bad = run("simulate " + binary3 + " --set data_in=abc --output-file x.csv");
    EXPECT_EQ(bad.code, 2) << bad.err;
    EXPECT_NE(bad.err.find("--set data_in: 'abc' is not hexadecimal bytes"), std::string::npos) << bad.err;
    EXPECT_FALSE(fs::exists(path("x.csv")));
    const auto info = run("info " + binary3);
    ASSERT_EQ(info.code, 0) << info.err;
    EXPECT_NE(info.out.find(" Binary "), std::string::npos) << info.out;
    EXPECT_NE(info.out.find("00ff10"), std::string::npos) << info.out;
}

// types3 (a) -> the FMI 2.0 fixture passthrough (p) -> types3 (b): ssc:Integer connectors between
// Int64, the FMI 2.0 Integer and Int8; ssc:Real between Float32, the FMI 2.0 Real and Float32.
const char* const mixed_ssd = R"(<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription version="1.0" name="mixed"
    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon">
  <ssd:System name="mixed">
    <ssd:Elements>
      <ssd:Component name="a" source="types3.fmu">
        <ssd:Connectors>
          <ssd:Connector name="i64_out" kind="output"><ssc:Integer/></ssd:Connector>
          <ssd:Connector name="f32_out" kind="output"><ssc:Real/></ssd:Connector>
        </ssd:Connectors>
      </ssd:Component>
      <ssd:Component name="p" source="passthrough.fmu">
        <ssd:Connectors>
          <ssd:Connector name="i_in" kind="input"><ssc:Integer/></ssd:Connector>
          <ssd:Connector name="i_out" kind="output"><ssc:Integer/></ssd:Connector>
          <ssd:Connector name="m_in" kind="input"><ssc:Real/></ssd:Connector>
          <ssd:Connector name="m_out" kind="output"><ssc:Real/></ssd:Connector>
        </ssd:Connectors>
      </ssd:Component>
      <ssd:Component name="b" source="types3.fmu">
        <ssd:Connectors>
          <ssd:Connector name="i8_in" kind="input"><ssc:Integer/></ssd:Connector>
          <ssd:Connector name="f32_in" kind="input"><ssc:Real/></ssd:Connector>
        </ssd:Connectors>
      </ssd:Component>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="a" startConnector="i64_out" endElement="p" endConnector="i_in"/>
      <ssd:Connection startElement="p" startConnector="i_out" endElement="b" endConnector="i8_in"/>
      <ssd:Connection startElement="a" startConnector="f32_out" endElement="p" endConnector="m_in"/>
      <ssd:Connection startElement="p" startConnector="m_out" endElement="b" endConnector="f32_in"/>
    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="0.1"/>
</ssd:SystemStructureDescription>
)";

TEST_F(fmi3_import, connections_map_float32_and_integer_widths_with_a_range_check) {
    fs::copy_file(fixture3("types3"), path("types3.fmu"));
    fs::copy_file(fixture("passthrough.fmu"), path("passthrough.fmu"));
    write_file(path("mixed.ssd"), mixed_ssd);
    const std::string outputs = " --output-variables a.f32_out,p.m_out,b.f32_out,a.i64_out,p.i_out,b.i8_out";
    const auto r = run("run mixed.ssd --set a.f32_in=0.1 --set a.i64_in=-100" + outputs +
                       " --step-size 0.1 --stop-time 0.2 --output-file m.csv");
    ASSERT_EQ(r.code, 0) << r.err;
    // The Float32 0.1 widens exactly to the double 0.100000001490116..., which rounds back to the
    // Float32 0.1 (nearest float); the Int64 -100 fits the Integer and the Int8. (Both fixtures copy
    // their inputs in fmi*DoStep: b sees a's outputs from the second step on.)
    const auto rows = csv("m.csv");
    ASSERT_EQ(rows.size(), 4u);
    EXPECT_EQ(rows[0], (std::vector<std::string>{"time", "a.f32_out", "p.m_out", "b.f32_out", "a.i64_out",
                                                 "p.i_out", "b.i8_out"}));
    EXPECT_EQ(rows[3],
              (std::vector<std::string>{"0.2", "0.1", "0.10000000149011612", "0.1", "-100", "-100", "-100"}));
    // Out of range at the set is a run error naming the input and the range, never a wrap.
    const auto big = run("run mixed.ssd --set a.i64_in=4294967296 --step-size 0.1 --output-file big.csv");
    EXPECT_EQ(big.code, 3) << big.err;
    EXPECT_NE(
        big.err.find("p.i_in: value 4294967296 is outside the range of Integer [-2147483648, 2147483647] "
                     "(it is not wrapped)"),
        std::string::npos)
        << big.err;
    const auto wide = run("run mixed.ssd --set a.i64_in=200 --step-size 0.1 --output-file wide.csv");
    EXPECT_EQ(wide.code, 3) << wide.err;
    EXPECT_NE(
        wide.err.find("b.i8_in: value 200 is outside the range of Int8 [-128, 127] (it is not wrapped)"),
        std::string::npos)
        << wide.err;
    // The run did not complete: the target is not written (what was recorded is in the .partial.csv).
    EXPECT_FALSE(fs::exists(path("big.csv")));
    EXPECT_FALSE(fs::exists(path("wide.csv")));
    EXPECT_NE(big.err.find("the run did not complete"), std::string::npos) << big.err;
}

// arrays3: array variables, one column per element (1-based, row-major; a name with a comma is
// quoted as every CSV field with one is), every get and set carrying whole arrays (the fixture
// refuses any other nValues).
class fmi3_arrays : public fmi3_import {};

const std::string arrays3_header =
    "time,y[1],y[2],y[3],\"m[1,1]\",\"m[1,2]\",\"m[1,3]\",\"m[2,1]\",\"m[2,2]\","
    "\"m[2,3]\",v[1],v[2],v[3],v[4],f[1],f[2],b[1],b[2],b[3],echo[1],echo[2]\n";

TEST_F(fmi3_arrays, records_each_element_in_row_major_order_in_process_and_isolated) {
    // y = 2 u (u = 1 2 3), m[i,j] = 100 i + 10 j + round(10 t), v[k] = k round(10 t) with n = 4
    // elements (the structural parameter's start), f = u[1..2] / 4, b = u > 1.5, echo = names.
    const std::string expected =
        arrays3_header + "0,2,4,6,110,120,130,210,220,230,0,0,0,0,0.25,0.5,0,1,1,\"left\",\"right\"\n"
                         "0.1,2,4,6,111,121,131,211,221,231,1,2,3,4,0.25,0.5,0,1,1,\"left\",\"right\"\n"
                         "0.2,2,4,6,112,122,132,212,222,232,2,4,6,8,0.25,0.5,0,1,1,\"left\",\"right\"\n";
    const auto in = run("simulate " + quoted3("arrays3") + " --output-file in.csv");
    ASSERT_EQ(in.code, 0) << in.err;
    EXPECT_EQ(read_file(path("in.csv")), expected);
    const auto out = run("simulate " + quoted3("arrays3") + " --isolate --output-file out.csv");
    ASSERT_EQ(out.code, 0) << out.err;
    EXPECT_EQ(read_file(path("out.csv")), expected);
}

TEST_F(fmi3_arrays, set_of_one_element_sends_the_whole_array) {
    const auto r = run("simulate " + quoted3("arrays3") +
                       " --set 'u[2]=5' --set 'names[2]=zz' --stop-time 0.1 --trace-fmi --output-file s.csv");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto rows = csv("s.csv");
    ASSERT_EQ(rows.size(), 3u);
    // y[2] = 10, f[2] = 1.25, b unchanged, echo[2] = zz; the other elements keep their starts.
    EXPECT_EQ(read_file(path("s.csv")),
              arrays3_header +
                  "0,2,10,6,110,120,130,210,220,230,0,0,0,0,0.25,1.25,0,1,1,\"left\",\"zz\"\n"
                  "0.1,2,10,6,111,121,131,211,221,231,1,2,3,4,0.25,1.25,0,1,1,\"left\",\"zz\"\n");
    // One set per array, with all its elements; one get per array and time (--trace-fmi: stdout).
    const std::string& trace = r.out;
    EXPECT_NE(trace.find("fmi3SetFloat64(vr=[2], nvr=1) -> fmi3OK value=[1, 5, 3]"), std::string::npos)
        << trace;
    EXPECT_NE(trace.find("fmi3SetString(vr=[8], nvr=1) -> fmi3OK value=[left, zz]"), std::string::npos)
        << trace;
    EXPECT_NE(trace.find("fmi3GetInt32(vr=[4], nvr=1) -> fmi3OK value=[111, 121, 131, 211, 221, 231]"),
              std::string::npos)
        << trace;
    std::size_t sets = 0;
    for (std::size_t at = trace.find("fmi3SetFloat64("); at != std::string::npos;
         at = trace.find("fmi3SetFloat64(", at + 1))
        ++sets;
    EXPECT_EQ(sets, 1u) << trace;
    // The isolated child gets the same values.
    const auto iso = run("simulate " + quoted3("arrays3") +
                         " --set 'u[2]=5' --set 'names[2]=zz' --stop-time 0.1 --isolate --output-file i.csv");
    ASSERT_EQ(iso.code, 0) << iso.err;
    EXPECT_EQ(read_file(path("i.csv")), read_file(path("s.csv")));
}

TEST_F(fmi3_arrays, an_input_file_names_elements_as_columns) {
    write_file(path("in.csv"), "time,u[2],u[3]\n0,7,1\n0.1,8,1\n0.2,9,1\n");
    const auto r = run("simulate " + quoted3("arrays3") +
                       " --input-file in.csv --output-variables 'y[1],y[2],y[3]' --output-file o.csv");
    ASSERT_EQ(r.code, 0) << r.err;
    // arrays3 computes y in fmi3DoStep from the inputs at the step's start; u[1] keeps its start 1.
    EXPECT_EQ(read_file(path("o.csv")), "time,y[1],y[2],y[3]\n0,2,14,2\n0.1,2,14,2\n0.2,2,16,2\n");
}

TEST_F(fmi3_arrays, set_of_a_structural_parameter_is_refused) {
    const auto r = run("simulate " + quoted3("arrays3") + " --set n=5 --output-file n.csv");
    EXPECT_EQ(r.code, 3) << r.err;
    EXPECT_NE(
        r.err.find("--set n: a structural parameter cannot be set: that needs FMI 3.0 Configuration Mode"),
        std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(path("n.csv")));
    // The same for an SSP parameter value bound to it (refused by the slave, before any step).
    fs::copy_file(fixture3("arrays3"), path("arrays3.fmu"));
    write_file(path("p.ssd"), R"(<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription version="1.0" name="one"
    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues">
  <ssd:System name="one">
    <ssd:Elements>
      <ssd:Component name="c" source="arrays3.fmu">
        <ssd:ParameterBindings>
          <ssd:ParameterBinding>
            <ssd:ParameterValues>
              <ssv:ParameterSet version="1.0" name="p">
                <ssv:Parameters>
                  <ssv:Parameter name="n"><ssv:Integer value="5"/></ssv:Parameter>
                </ssv:Parameters>
              </ssv:ParameterSet>
            </ssd:ParameterValues>
          </ssd:ParameterBinding>
        </ssd:ParameterBindings>
      </ssd:Component>
    </ssd:Elements>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="0.2"/>
</ssd:SystemStructureDescription>
)");
    const auto ssp = run("run p.ssd --step-size 0.1 --output-file p.csv");
    EXPECT_EQ(ssp.code, 3) << ssp.err;
    EXPECT_NE(ssp.err.find("c.n: a structural parameter cannot be set"), std::string::npos) << ssp.err;
    EXPECT_FALSE(fs::exists(path("p.csv")));
}

TEST_F(fmi3_arrays, info_lists_the_elements_with_the_arrays_dimensions) {
    const auto r = run("info " + quoted3("arrays3"));
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("variables (27)"), std::string::npos) << r.out;
    for (const char* text :
         {"m[2,3]   4  Int32[2x3]", "v[4]     5  Float64[4]", "u[2]     2  Float64[3] input",
          "names[2] 8  String[2]  parameter", "n        1  UInt64     structuralParameter"})
        EXPECT_NE(r.out.find(text), std::string::npos) << text << " not in:\n" << r.out;
}

// arrays3's modelDescription.xml with `from` replaced by `to`, as bad3.fmu (no binary: the
// description is refused before one is looked for).
void write_changed_arrays3(const fs::path& fmu, const std::string& from, const std::string& to) {
    std::string xml = read_file(FLM_FMI3_FIXTURE_SOURCE_DIR "/arrays3/modelDescription.xml");
    const auto at = xml.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    xml.replace(at, from.size(), to);
    write_zip(fmu, {{"modelDescription.xml", xml}});
}

TEST_F(fmi3_arrays, a_bad_start_count_and_a_non_structural_dimension_are_refused_with_their_line) {
    const std::vector<std::tuple<std::string, std::string, std::string>> cases = {
        {"start=\"1 2 3\"", "start=\"1 2\"",
         "bad3.fmu/modelDescription.xml:11: variable 'u': 2 start values for 3 array elements"},
        {"<Dimension valueReference=\"1\"/>", "<Dimension valueReference=\"3\"/>",
         "bad3.fmu/modelDescription.xml:22: variable 'v': <Dimension valueReference='3'> names 'y', a "
         "Float64 "
         "variable that is not a structural parameter"}};
    for (const auto& [from, to, message] : cases) {
        SCOPED_TRACE(to);
        write_changed_arrays3(path("bad3.fmu"), from, to);
        for (const std::string command : {"info bad3.fmu", "simulate bad3.fmu --output-file bad.csv"}) {
            const auto r = run(command);
            EXPECT_EQ(r.code, 3) << r.err;
            EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
            EXPECT_FALSE(fs::exists(path("bad.csv")));
        }
    }
}

// arrays3 (a) -> the FMI 2.0 passthrough (p) -> arrays3 (b): SSP connectors name array elements.
const char* const arrays_ssd = R"(<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription version="1.0" name="arr"
    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon">
  <ssd:System name="arr">
    <ssd:Elements>
      <ssd:Component name="a" source="arrays3.fmu">
        <ssd:Connectors>
          <ssd:Connector name="y[2]" kind="output"><ssc:Real/></ssd:Connector>
        </ssd:Connectors>
      </ssd:Component>
      <ssd:Component name="p" source="passthrough.fmu">
        <ssd:Connectors>
          <ssd:Connector name="m_in" kind="input"><ssc:Real/></ssd:Connector>
          <ssd:Connector name="m_out" kind="output"><ssc:Real/></ssd:Connector>
        </ssd:Connectors>
      </ssd:Component>
      <ssd:Component name="b" source="arrays3.fmu">
        <ssd:Connectors>
          <ssd:Connector name="u[3]" kind="input"><ssc:Real/></ssd:Connector>
        </ssd:Connectors>
      </ssd:Component>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="a" startConnector="y[2]" endElement="p" endConnector="m_in"/>
      <ssd:Connection startElement="p" startConnector="m_out" endElement="b" endConnector="u[3]"/>
    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="0.2"/>
</ssd:SystemStructureDescription>
)";

TEST_F(fmi3_arrays, connectors_name_array_elements_in_a_system_with_an_fmi2_fmu) {
    fs::copy_file(fixture3("arrays3"), path("arrays3.fmu"));
    fs::copy_file(fixture("passthrough.fmu"), path("passthrough.fmu"));
    write_file(path("arr.ssd"), arrays_ssd);
    const std::string args = " --set 'a.u[2]=5' --output-variables 'a.y[2],p.m_out,b.u[3],b.y[3],b.y[1]' "
                             "--step-size 0.1";
    const auto r = run("run arr.ssd" + args + " --output-file r.csv");
    ASSERT_EQ(r.code, 0) << r.err;
    // a.y[2] = 2 * 5; the passthrough copies its input in fmi2DoStep, and arrays3 computes y in
    // fmi3DoStep: b.y[3] = 2 * 10 from the second step on. b.y[1] stays 2 * 1: the set of u[3]
    // sends the whole array with u[1] and u[2] as they were.
    EXPECT_EQ(read_file(path("r.csv")), "time,a.y[2],p.m_out,b.u[3],b.y[3],b.y[1]\n"
                                        "0,10,0,0,0,2\n"
                                        "0.1,10,10,10,0,2\n"
                                        "0.2,10,10,10,20,2\n");
    const auto iso = run("run arr.ssd" + args + " --isolate --output-file i.csv");
    ASSERT_EQ(iso.code, 0) << iso.err;
    EXPECT_EQ(read_file(path("i.csv")), read_file(path("r.csv")));
}

// binary3 (a) -> binary3 (b) through ssc:Binary connectors.
const char* const binary_ssd = R"(<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription version="1.0" name="bin"
    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon">
  <ssd:System name="bin">
    <ssd:Elements>
      <ssd:Component name="a" source="binary3.fmu">
        <ssd:Connectors>
          <ssd:Connector name="data_out" kind="output"><ssc:Binary mime-type="application/octet-stream"/></ssd:Connector>
        </ssd:Connectors>
      </ssd:Component>
      <ssd:Component name="b" source="binary3.fmu">
        <ssd:Connectors>
          <ssd:Connector name="data_in" kind="input"><ssc:Binary/></ssd:Connector>
        </ssd:Connectors>
      </ssd:Component>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="a" startConnector="data_out" endElement="b" endConnector="data_in"/>
    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="0.2"/>
</ssd:SystemStructureDescription>
)";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos)
        text.replace(at, from.size(), to);
    return text;
}

TEST_F(fmi3_import, binary_connectors_link_binary_variables_and_refuse_other_types) {
    fs::copy_file(fixture3("binary3"), path("binary3.fmu"));
    fs::copy_file(fixture("passthrough.fmu"), path("passthrough.fmu"));
    write_file(path("bin.ssd"), binary_ssd);
    // a.data_out = 0102ab reversed; b reverses it back. b's output lags by two samples: the master
    // reads a.data_out in Initialization Mode, before a has computed it (no bytes), and binary3
    // computes its output in fmi3DoStep from the input it had at the step's start.
    const std::string expected = "time,a.data_out,a.nothing,b.data_out,b.nothing\n"
                                 "0,ab0201,,,\n0.1,ab0201,,,\n0.2,ab0201,,0102ab,\n";
    for (const char* isolate : {"", " --isolate"}) {
        SCOPED_TRACE(isolate);
        const auto r = run(
            std::string("run bin.ssd --set a.data_in=0102AB --step-size 0.1 --output-file b.csv") + isolate);
        ASSERT_EQ(r.code, 0) << r.err;
        EXPECT_EQ(read_file(path("b.csv")), expected);
    }
    // ssc:Binary on a variable of another type, and another type on a Binary variable.
    write_file(path("real.ssd"),
               replaced(binary_ssd, R"(kind="input"><ssc:Binary/>)", R"(kind="input"><ssc:Real/>)"));
    const auto real = run("run real.ssd --output-file x.csv");
    EXPECT_EQ(real.code, 3) << real.err;
    EXPECT_NE(
        real.err.find(
            "real.ssd:12: connector 'b.data_in' is declared ssc:Real, but the FMU's variable is Binary"),
        std::string::npos)
        << real.err;
    write_file(path("onreal.ssd"),
               replaced(replaced(replaced(binary_ssd, R"(<ssd:Component name="b" source="binary3.fmu">)",
                                          R"(<ssd:Component name="b" source="passthrough.fmu">)"),
                                 R"(name="data_in" kind="input")", R"(name="m_in" kind="input")"),
                        R"(endConnector="data_in")", R"(endConnector="m_in")"));
    const auto onreal = run("run onreal.ssd --output-file x.csv");
    EXPECT_EQ(onreal.code, 3) << onreal.err;
    EXPECT_NE(onreal.err.find("connector 'b.m_in' is declared ssc:Binary, but the FMU's variable is Real"),
              std::string::npos)
        << onreal.err;
    // Untyped connectors: the connection itself refuses Binary -> String.
    write_file(
        path("string.ssd"),
        replaced(
            replaced(replaced(replaced(binary_ssd, R"(<ssd:Component name="b" source="binary3.fmu">)",
                                       R"(<ssd:Component name="b" source="passthrough.fmu">)"),
                              R"(<ssd:Connector name="data_in" kind="input"><ssc:Binary/></ssd:Connector>)",
                              R"(<ssd:Connector name="s_in" kind="input"/>)"),
                     R"(endConnector="data_in")", R"(endConnector="s_in")"),
            R"(<ssc:Binary mime-type="application/octet-stream"/>)", ""));
    const auto str = run("run string.ssd --output-file x.csv");
    EXPECT_EQ(str.code, 3) << str.err;
    EXPECT_NE(str.err.find("connection a.data_out -> b.s_in: types differ (Binary -> String)"),
              std::string::npos)
        << str.err;
    EXPECT_FALSE(fs::exists(path("x.csv")));
}

} // namespace
