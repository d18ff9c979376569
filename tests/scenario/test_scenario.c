/* Scenario files: values and defaults, comments, --set, and a table of bad scenarios. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "bad_scenario.h"
#include "mlpv/scenario.h"
#include "scenario_impl.h"

static int near(double a, double b)
{
    return fabs(a - b) <= 1e-9 * (1 + fabs(b));
}
#define NEAR(a, b) assert_true(near((a), (b)))

static mlpv_scenario *parse_ok(const char *text, const char *origin, const char *const *sets,
                               int nsets)
{
    mlpv_scenario *s = NULL;
    mlpv_error err;
    mlpv_status st = mlpv_scenario_parse(text, origin, sets, nsets, &s, &err);
    if (st) {
        char buf[800];
        mlpv_error_format(&err, buf, sizeof buf);
        print_error("unexpected error: %s\n", buf);
    }
    assert_int_equal(st, MLPV_OK);
    assert_non_null(s);
    return s;
}

static const char FULL[] =
    "// a full scenario\n"
    "{\n"
    "  \"name\": \"full\",\n"
    "  \"gravity\": 9.8,\n"
    "  \"bridge\": {\"model\": \"simply_supported\", \"length\": 20.0, \"mass_per_length\": "
    "1.0e4,\n"
    "             \"EI\": 2.5938e9, \"damping_ratio\": [0.05, 0.04, 0.03], \"modes\": 3},\n"
    "  \"vehicles\": [{\"model\": \"sprung_mass\", \"mass\": 3.0e4, \"frequency\": 15.0,\n"
    "                \"damping_ratio\": 0.10, \"position\": 0.0, \"speed\": 30.0}],\n"
    "  \"platoon\": {\"count\": 3, \"spacing\": 15.0},\n"
    "  \"road\": {\"profile\": \"bump\", \"at\": 5, \"length\": 1, \"height\": 0.01, \"patch\": "
    "0.2,\n"
    "           \"features\": [{\"profile\": \"pothole\", \"at\": 12, \"length\": 0.5,\n"
    "                         \"height\": 0.02, \"shape\": \"rectangular\"},\n"
    "                        {\"profile\": \"iso8608\", \"class\": \"B\", \"seed\": 7,\n"
    "                         \"band\": [0.05, 2]}]},\n"
    "  \"contact\": \"unilateral\",\n"
    "  \"simulate\": {\"duration\": 3, \"output_step\": 0.002, \"points\": [5, 10],\n"
    "               \"rtol\": 1e-7, \"atol\": 1e-10},\n"
    "  \"analyze\": {\"grid\": {\"count\": 11}, \"speeds\": [20, 30],\n"
    "              \"inputs\": [\"d\", \"d2\", \"road\"], \"outputs\": [\"w@10\", \"a@5\", "
    "\"W\"],\n"
    "              \"compute\": [\"eig\", \"pdlf\"], \"modes\": 2, \"stream\": {\"spacing\": 15},\n"
    "              \"knots\": 4, \"rate\": [-1, 1]},\n"
    "  \"tune\": {\"suspension\": {\"law\": \"skyhook\", \"bounds\": {\"c_sky\": [0, 1e5]}},\n"
    "           \"algorithm\": \"LN_COBYLA\"}\n"
    "}\n";

static void test_full(void **state)
{
    (void)state;
    mlpv_scenario *s = parse_ok(FULL, "<test>", NULL, 0);
    assert_string_equal(s->name, "full");
    assert_string_equal(s->path, "");
    NEAR(s->gravity, 9.8);
    const mlpv_plant *p = s->plant;
    assert_non_null(p);
    assert_int_equal(p->cont->nmodes, 3);
    NEAR(p->cont->length, 20.0);
    NEAR(p->gravity, 9.8);
    assert_int_equal(p->contact, MLPV_CONTACT_UNILATERAL);
    assert_int_equal(p->nveh, 3);
    for (int k = 0; k < 3; k++) {
        assert_string_equal(p->veh[k].model, "sprung_mass");
        NEAR(p->veh[k].position, -15.0 * k);
        NEAR(p->veh[k].speed, 30.0);
        NEAR(p->veh[k].mass, 3.0e4);
    }
    assert_int_equal(p->ncontacts, 3);
    NEAR(s->sim.duration, 3);
    assert_int_equal(s->duration_given, 1);
    NEAR(s->sim.output_step, 0.002);
    NEAR(s->sim.rtol, 1e-7);
    NEAR(s->sim.atol, 1e-10);
    assert_int_equal(s->npoints, 2);
    assert_int_equal(s->sim.npoints, 2);
    assert_ptr_equal(s->sim.points, s->points);
    NEAR(s->points[0], 5);
    NEAR(s->points[1], 10);
    const mlpv_scenario_analyze *a = &s->analyze;
    assert_int_equal(a->present, 1);
    assert_int_equal(a->grid_given, 1);
    assert_int_equal(a->count, 11);
    /* the last vehicle starts at -30 and leaves x = 20 after 50 m: vehicle 1 is then at 50 */
    NEAR(a->from, 0);
    NEAR(a->to, 50);
    assert_int_equal(a->nspeeds, 2);
    NEAR(a->speeds[1], 30);
    assert_int_equal(a->ninputs, 3);
    assert_string_equal(a->inputs[1], "d2");
    assert_int_equal(a->noutputs, 3);
    assert_string_equal(a->outputs[1], "a@5");
    assert_int_equal(a->eig, 1);
    assert_int_equal(a->pdlf, 1);
    assert_int_equal(a->h2, 0);
    assert_int_equal(a->hinf, 0);
    assert_int_equal(a->lyap, 0);
    assert_int_equal(a->modes, 2);
    NEAR(a->stream_spacing, 15);
    assert_int_equal(a->knots, 4);
    assert_int_equal(a->rate_given, 1);
    NEAR(a->rate[0], -1);
    NEAR(a->rate[1], 1);
    assert_true(s->has_tune);
    assert_non_null(mlpv__scn_doc_json(s));
    const cJSON *alg = cJSON_GetObjectItemCaseSensitive(mlpv__scn_doc_tune(s), "algorithm");
    assert_true(cJSON_IsString(alg));
    assert_string_equal(alg->valuestring, "LN_COBYLA");
    mlpv_scenario_free(s);
}

static const char MINIMAL[] =
    "{\n"
    "  \"bridge\": {\"length\": 20, \"mass_per_length\": 1e4, \"first_frequency\": 2, \"modes\": "
    "4},\n"
    "  \"vehicles\": [{\"model\": \"force\", \"mass\": 1e4, \"position\": 0, \"speed\": 20}]\n"
    "}\n";

static void test_defaults(void **state)
{
    (void)state;
    mlpv_scenario *s = parse_ok(MINIMAL, "some/dir/my.scenario.json", NULL, 0);
    assert_string_equal(s->name, "my.scenario");
    assert_string_equal(s->path, "some/dir/my.scenario.json");
    NEAR(s->gravity, 9.81);
    assert_int_equal(s->plant->nveh, 1);
    assert_int_equal(s->plant->contact, MLPV_CONTACT_BILATERAL);
    assert_int_equal(s->plant->cont->nmodes, 4);
    assert_int_equal(s->npoints, 3);
    NEAR(s->points[0], 5);
    NEAR(s->points[1], 10);
    NEAR(s->points[2], 15);
    assert_int_equal(s->duration_given, 0);
    assert_true(s->sim.duration <= 0);
    NEAR(s->sim.output_step, 0.001);
    const mlpv_scenario_analyze *a = &s->analyze;
    assert_int_equal(a->present, 0);
    assert_int_equal(a->count, 201);
    NEAR(a->from, 0);
    NEAR(a->to, 20);
    assert_int_equal(a->eig + a->h2 + a->hinf + a->lyap, 4);
    assert_int_equal(a->cqlf + a->pdlf + a->l2gain, 0);
    assert_int_equal(a->knots, 5);
    assert_int_equal(a->modes, 0);
    assert_int_equal(a->ninputs, 1);
    assert_string_equal(a->inputs[0], "d");
    assert_int_equal(a->noutputs, 1);
    assert_string_equal(a->outputs[0], "w@10");
    assert_false(s->has_tune);
    assert_null(mlpv__scn_doc_tune(s));
    mlpv_scenario_free(s);

    s = parse_ok(MINIMAL, "<demo>", NULL, 0);
    assert_string_equal(s->name, "scenario");
    mlpv_scenario_free(s);
    s = parse_ok(MINIMAL, NULL, NULL, 0);
    assert_string_equal(s->name, "scenario");
    mlpv_scenario_free(s);
}

/* A platoon travelling towards -x: copies trail at larger x; the grid starts at L. */
static void test_reverse_platoon(void **state)
{
    (void)state;
    const char *text =
        "{\"bridge\": {\"length\": 30, \"mass_per_length\": 8e3, \"EI\": 3e9, \"modes\": 2,\n"
        "  \"damping_ratio\": 0.02},\n"
        " \"vehicles\": [{\"model\": \"quarter_car\", \"body_mass\": 1e4, \"axle_mass\": 1e3,\n"
        "   \"suspension_stiffness\": 4e5, \"suspension_damping\": 1e4, \"tyre_stiffness\": 3e6,\n"
        "   \"position\": 35, \"speed\": -25}],\n"
        " \"platoon\": {\"count\": 2, \"spacing\": 10}}";
    mlpv_scenario *s = parse_ok(text, "<t>", NULL, 0);
    assert_int_equal(s->plant->nveh, 2);
    NEAR(s->plant->veh[0].position, 35);
    NEAR(s->plant->veh[1].position, 45);
    assert_string_equal(s->plant->veh[1].model, "quarter_car");
    NEAR(s->analyze.from, 30);
    /* the last one leaves x = 0 after 45 m: vehicle 1 is then at 35 - 45 = -10 */
    NEAR(s->analyze.to, -10);
    mlpv_scenario_free(s);
}

static void test_set(void **state)
{
    (void)state;
    const char *sets[] = {"vehicles[0].speed=25",
                          "road.profile=bump",
                          "road.at=3",
                          "road.length=0.5",
                          "road.height=0.01",
                          "simulate.points=[1, 2.5]",
                          "simulate.duration=5",
                          "name=\"renamed\"",
                          "bridge.modes=2",
                          "bridge.damping_ratio=[0.01,0.02]"};
    const char *text =
        "{\n"
        "  \"bridge\": {\"length\": 20, \"mass_per_length\": 1e4, \"EI\": 2.5938e9,\n"
        "             \"damping_ratio\": 0.05, \"modes\": 10},\n"
        "  \"vehicles\": [{\"model\": \"force\", \"mass\": 1e4, \"position\": 0,\n"
        "                \"speed\": 20}],\n"
        "  \"road\": {\"profile\": \"smooth\"}\n"
        "}\n";
    mlpv_scenario *s = parse_ok(text, "<t>", sets, (int)(sizeof sets / sizeof sets[0]));
    NEAR(s->plant->veh[0].speed, 25);
    assert_int_equal(s->npoints, 2);
    NEAR(s->points[1], 2.5);
    NEAR(s->sim.duration, 5);
    assert_string_equal(s->name, "renamed");
    assert_int_equal(s->plant->cont->nmodes, 2);
    /* the overrides are in the kept tree */
    const cJSON *road = cJSON_GetObjectItemCaseSensitive(mlpv__scn_doc_json(s), "road");
    assert_string_equal(cJSON_GetObjectItemCaseSensitive(road, "profile")->valuestring, "bump");
    mlpv_scenario_free(s);
}

static void test_strip_comments(void **state)
{
    (void)state;
    char text[] = "{ // line comment \"not a string\n"
                  "  \"url\": \"http://x\", /* block\n"
                  "  comment */ \"a\": \"a\\\\\", // after an escaped backslash\n"
                  "  \"b\": \"/* not a comment */\", \"c\": \"say \\\"//\\\" ok\"\n"
                  "}\n";
    char orig[sizeof text];
    memcpy(orig, text, sizeof text);
    size_t n = strlen(text);
    assert_int_equal(mlpv_json_strip_comments(text, NULL), MLPV_OK);
    assert_int_equal(strlen(text), n);
    for (size_t i = 0; i < n; i++) /* every newline stays where it was */
        assert_int_equal(text[i] == '\n', orig[i] == '\n');
    assert_null(strstr(text, "line comment"));
    assert_null(strstr(text, "block"));
    assert_null(strstr(text, "after an escaped"));
    assert_non_null(strstr(text, "\"b\": \"/* not a comment */\""));
    cJSON *j = cJSON_Parse(text);
    assert_non_null(j);
    assert_string_equal(cJSON_GetObjectItemCaseSensitive(j, "url")->valuestring, "http://x");
    assert_string_equal(cJSON_GetObjectItemCaseSensitive(j, "a")->valuestring, "a\\");
    assert_string_equal(cJSON_GetObjectItemCaseSensitive(j, "b")->valuestring,
                        "/* not a comment */");
    assert_string_equal(cJSON_GetObjectItemCaseSensitive(j, "c")->valuestring, "say \"//\" ok");
    cJSON_Delete(j);

    char bad[] = "{\n\"a\": 1 /* never\nclosed\n}";
    mlpv_error err;
    mlpv_error_clear(&err);
    assert_int_equal(mlpv_json_strip_comments(bad, &err), MLPV_ESCENARIO);
    assert_int_equal(err.line, 2);
}

/* Names survive comments in a whole scenario, and lines stay right after block comments. */
static void test_comments_in_scenario(void **state)
{
    (void)state;
    const char *text =
        "/* header\n"
        "   spanning lines */\n"
        "{\n"
        "  \"name\": \"http://x\", // a URL-like name is still a name\n"
        "  \"bridge\": {\"length\": 20, \"mass_per_length\": 1e4, /* EI */ \"EI\": 2.5938e9,\n"
        "             \"modes\": 3},\n"
        "  \"vehicles\": [{\"model\": \"force\", \"mass\": 1e4, \"position\": 0, \"speed\": 20}],\n"
        "  \"tune\": {\"note\": \"a\\\\\", \"structure\": {\"law\": \"velocity_feedback\", \"sensor\": 10,\n"
        "           \"bounds\": {\"gain\": [0, 1]}}} // the note ends in a backslash\n"
        "}\n";
    mlpv_scenario *s = NULL;
    mlpv_error err;
    /* the name holds a '/', which is refused: it names the output directory */
    assert_int_equal(mlpv_scenario_parse(text, "<t>", NULL, 0, &s, &err), MLPV_ESCENARIO);
    assert_string_equal(err.path, "name");
    assert_int_equal(err.line, 4);
    const char *sets[] = {"name=plain"};
    s = parse_ok(text, "<t>", sets, 1);
    const cJSON *note = cJSON_GetObjectItemCaseSensitive(mlpv__scn_doc_tune(s), "note");
    assert_string_equal(note->valuestring, "a\\");
    mlpv_scenario_free(s);
}

/* Lines stay right through CRLF endings, a BOM, and strings holding brackets and quotes. */
static void test_lines(void **state)
{
    (void)state;
    const char *text =
        "\xEF\xBB\xBF{\r\n"
        "  \"name\": \"a } ] { [ \\\" , : weird\",\r\n"
        "  \"tune\": {\"note\": \"] }\", \"structure\": {\"law\": \"velocity_feedback\", \"sensor\": 1, \"bounds\": {\"gain\": [0, 1]}}},\r\n"
        "  \"bridge\": {\"length\": 20, \"mass_per_length\": 1e4, \"EI\": 2.5938e9,\r\n"
        "             \"modes\": 3},\r\n"
        "  \"vehicles\": [{\"model\": \"force\", \"mass\": 1e4, \"position\": 0,\r\n"
        "                \"speed\": 20}],\r\n"
        "  \"simulate\": {\"points\": [1, 2,\r\n"
        "     3, 40]}\r\n"
        "}\r\n";
    mlpv_scenario *s = NULL;
    mlpv_error err;
    assert_int_equal(mlpv_scenario_parse(text, "<t>", NULL, 0, &s, &err), MLPV_ESCENARIO);
    assert_string_equal(err.path, "simulate.points[3]");
    assert_int_equal(err.line, 9);
    /* replacing one array element through --set */
    const char *sets[] = {"simulate.points[3]=7"};
    s = parse_ok(text, "<t>", sets, 1);
    NEAR(s->points[3], 7);
    assert_string_equal(s->name, "a } ] { [ \" , : weird");
    mlpv_scenario_free(s);
    const char *bad[] = {"simulate.points[2]=-1"};
    assert_int_equal(mlpv_scenario_parse(text, "<t>", bad, 1, &s, &err), MLPV_ESCENARIO);
    assert_string_equal(err.path, "simulate.points[2]");
    assert_int_equal(err.line, 0);
}

/* Every prefix of a valid scenario fails cleanly (no crash, no leak under ASan). */
static void test_truncations(void **state)
{
    (void)state;
    size_t n = strlen(FULL);
    char buf[sizeof FULL];
    for (size_t k = 0; k + 1 < n; k++) { /* up to the closing brace, excluded */
        memcpy(buf, FULL, k);
        buf[k] = '\0';
        mlpv_scenario *s = NULL;
        mlpv_error err;
        mlpv_status st = mlpv_scenario_parse(buf, "<t>", NULL, 0, &s, &err);
        assert_int_equal(st, MLPV_ESCENARIO);
        assert_null(s);
    }
}

static void write_file(const char *name, const char *text)
{
    FILE *f = fopen(name, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static void test_table_and_load(void **state)
{
    (void)state;
    write_file("scn_profile.csv", "x,h\n# comment\n0,0\n1, 0.01\n\n2,0\n");
    write_file("scn_profile_bad.csv", "x,h\n0,0\n1;0.01\n");
    write_file("scn_profile_order.csv", "0,0\n2,0.01\n1,0\n");
    const char *text =
        "{\n"
        "  \"bridge\": {\"length\": 20, \"mass_per_length\": 1e4, \"EI\": 2.5938e9,\n"
        "             \"modes\": 3},\n"
        "  \"vehicles\": [{\"model\": \"force\", \"mass\": 1e4, \"position\": 0,\n"
        "                \"speed\": 20}],\n"
        "  \"road\": {\"profile\": \"table\",\n"
        "           \"file\": \"scn_profile.csv\"}\n"
        "}\n";
    mlpv_scenario *s = parse_ok(text, "./scn_table.json", NULL, 0);
    assert_string_equal(s->name, "scn_table");
    mlpv_scenario_free(s);

    mlpv_error err;
    const char *bad[] = {"road.file=scn_profile_bad.csv"};
    s = NULL;
    assert_int_equal(mlpv_scenario_parse(text, "./scn_table.json", bad, 1, &s, &err),
                     MLPV_ESCENARIO);
    assert_null(s);
    assert_string_equal(err.path, "road.file");
    assert_non_null(strstr(err.message, "scn_profile_bad.csv:3"));
    const char *order[] = {"road.file=scn_profile_order.csv"};
    assert_int_equal(mlpv_scenario_parse(text, "./scn_table.json", order, 1, &s, &err),
                     MLPV_ESCENARIO);
    assert_non_null(strstr(err.message, "scn_profile_order.csv:3"));
    const char *missing[] = {"road.file=no_such_file.csv"};
    assert_int_equal(mlpv_scenario_parse(text, "./scn_table.json", missing, 1, &s, &err),
                     MLPV_ESCENARIO);
    assert_string_equal(err.path, "road.file");

    write_file("scn_load.json", text);
    s = NULL;
    assert_int_equal(mlpv_scenario_load("scn_load.json", NULL, 0, &s, &err), MLPV_OK);
    assert_string_equal(s->name, "scn_load");
    assert_string_equal(s->path, "scn_load.json");
    mlpv_scenario_free(s);
    assert_int_equal(mlpv_scenario_load("no_such_scenario.json", NULL, 0, &s, &err), MLPV_EIO);
    assert_null(s);
    mlpv_scenario_free(NULL);
}

static void test_error_format(void **state)
{
    (void)state;
    const char *text =
        "{\n"
        "  \"bridge\": {\"length\": 20, \"mass_per_length\": 1e4, \"EI\": 2.5938e9,\n"
        "             \"modes\": 3},\n"
        "  \"vehicles\": [{\"model\": \"force\", \"mass\": 1e4, \"position\": 0,\n"
        "                \"speed\": 20},\n"
        "               {\"model\": \"force\", \"mass\": 1e4, \"position\": -5, \"speed\": 20},\n"
        "               {\"model\": \"force\", \"position\": -10, \"speed\": 20,\n"
        "                \"mass\": -3}]\n"
        "}\n";
    mlpv_scenario *s = NULL;
    mlpv_error err;
    assert_int_equal(mlpv_scenario_parse(text, "<t>", NULL, 0, &s, &err), MLPV_ESCENARIO);
    char buf[600];
    mlpv_error_format(&err, buf, sizeof buf);
    assert_string_equal(buf, "vehicles[2].mass: must be > 0 (got -3), line 8");
}

/* ---- the table of bad scenarios ---------------------------------------------------- */

#define BR                                                                                         \
    "\"bridge\": {\"length\": 20, \"mass_per_length\": 1e4, \"EI\": 2.5938e9, \"modes\": 3},\n"
#define VH "\"vehicles\": [{\"model\": \"force\", \"mass\": 1e4, \"position\": 0, \"speed\": 20}]"
/* "{", bridge on line 2, vehicles on line 3, then X from line 4 */
#define WITH(X) "{\n" BR VH ",\n" X "\n}\n"
#define SPRUNG(X)                                                                                  \
    "{\n" BR "\"vehicles\": [{\"model\": \"sprung_mass\", \"position\": 0, \"speed\": 20,\n"       \
    "  \"mass\": 1e4, " X "}]\n}\n"
#define BRIDGE(X) "{\n\"bridge\": {\"length\": 20, \"mass_per_length\": 1e4,\n" X "},\n" VH "\n}\n"

typedef struct {
    const char *what, *text;
    const char *set; /* one --set, or NULL */
    const char *path;
    int line;
    const char *msg; /* substring of the message */
} bad_case;

static const bad_case BAD[] = {
    {"syntax: missing comma", "{\n" BR "\"vehicles\": [\n{\"model\": \"force\" \"mass\": 1}]\n}",
     NULL, "", 4, "syntax"},
    {"syntax: trailing comma", "{\n\"name\": \"x\",\n}", NULL, "", 3, "near '}'"},
    {"syntax: NaN literal", WITH("\"gravity\": NaN"), NULL, "", 4, "syntax"},
    {"syntax: unterminated comment", WITH("/* \"gravity\": 1"), NULL, "", 4, "unterminated"},
    {"empty text", "  \n ", NULL, "", 0, "empty"},
    {"not an object", "[1, 2]", NULL, "", 1, "JSON object"},
    {"unknown top key", WITH("\"vehicels\": 1"), NULL, "vehicels", 4, "unknown key"},
    {"case-sensitive key", WITH("\"Gravity\": 9.81"), NULL, "Gravity", 4, "unknown key"},
    {"duplicate key", WITH("\"gravity\": 9.8,\n\"gravity\": 9.81"), NULL, "gravity", 5,
     "duplicate"},
    {"duplicate nested key",
     "{\n" BR "\"vehicles\": [{\"model\": \"force\", \"mass\": 1e4, \"position\": 0,\n"
     "\"speed\": 20,\n\"speed\": 30}]\n}",
     NULL, "vehicles[0].speed", 5, "duplicate"},
    {"wrong type: string", WITH("\"gravity\": \"9.81\""), NULL, "gravity", 4,
     "must be a number (got a string)"},
    {"wrong type: null", WITH("\"gravity\": null"), NULL, "gravity", 4, "(got null)"},
    {"wrong type: boolean", SPRUNG("\"frequency\": true, \"damping_ratio\": 0.1"), NULL,
     "vehicles[0].frequency", 4, "got a boolean"},
    {"1e400", WITH("\"gravity\": 1e400"), NULL, "gravity", 4, "finite"},
    {"-1e400", BRIDGE("\"EI\": -1e400, \"modes\": 3"), NULL, "bridge.EI", 3, "finite"},
    {"negative mass",
     "{\n" BR "\"vehicles\": [\n{\"model\": \"force\",\n\"mass\": -3, \"position\": 0, "
     "\"speed\": 20}]\n}",
     NULL, "vehicles[0].mass", 5, "must be > 0 (got -3)"},
    {"mass 0",
     "{\n" BR "\"vehicles\": [{\"model\": \"force\", \"position\": 0, \"speed\": 20,\n"
     "\"mass\": 0}]\n}",
     NULL, "vehicles[0].mass", 4, "must be > 0 (got 0)"},
    {"duplicate key inside a vehicle",
     SPRUNG("\"frequency\": 2, \"damping_ratio\": 0.1,\n\"mass\": 0"), NULL, "vehicles[0].mass", 5,
     "first given at line 4"},
    {"mass 0 (quarter_car)",
     "{\n" BR "\"vehicles\": [{\"model\": \"quarter_car\", \"position\": 0, \"speed\": 20,\n"
     "\"body_mass\": 0, \"axle_mass\": 1e3, \"suspension_stiffness\": 4e5,\n"
     "\"suspension_damping\": 1e4, \"tyre_stiffness\": 3e6}]\n}",
     NULL, "vehicles[0].body_mass", 4, "must be > 0 (got 0)"},
    {"modes 0", BRIDGE("\"EI\": 2.5938e9,\n\"modes\": 0"), NULL, "bridge.modes", 4, ">= 1"},
    {"modes 2.5", BRIDGE("\"EI\": 2.5938e9,\n\"modes\": 2.5"), NULL, "bridge.modes", 4, "integer"},
    {"modes missing", BRIDGE("\"EI\": 2.5938e9"), NULL, "bridge.modes", 2, "required"},
    {"both EI and first_frequency",
     BRIDGE("\"EI\": 2.5938e9, \"modes\": 3,\n\"first_frequency\": 2"), NULL,
     "bridge.first_frequency", 4, "not both"},
    {"neither EI nor first_frequency", BRIDGE("\"modes\": 3"), NULL, "bridge", 2, "EI"},
    {"damping_ratio array of wrong length",
     BRIDGE("\"EI\": 2.5938e9, \"modes\": 3,\n\"damping_ratio\": [0.01, 0.02]"), NULL,
     "bridge.damping_ratio", 4, "one entry per mode"},
    {"damping_ratio 1",
     BRIDGE("\"EI\": 2.5938e9, \"modes\": 3,\n\"damping_ratio\": [0.01, 0.02,\n1]"), NULL,
     "bridge.damping_ratio[2]", 5, "[0, 1)"},
    {"unknown bridge model", BRIDGE("\"EI\": 2.5938e9, \"modes\": 3,\n\"model\": \"beam\""), NULL,
     "bridge.model", 4, "simply_supported"},
    {"keys of another bridge model",
     BRIDGE("\"EI\": 2.5938e9, \"modes\": 3,\n\"model\": \"complex_modes\""), NULL, "bridge.length",
     2, "unknown key (allowed in a complex_modes bridge"},
    {"damper off the bridge",
     BRIDGE("\"EI\": 2.5938e9, \"modes\": 3,\n\"dampers\": [{\"x\": 25, \"c\": 1}]"), NULL,
     "bridge.dampers[0].x", 4, "must be on the bridge"},
    {"missing bridge", "{\n" VH "\n}", NULL, "bridge", 1, "required"},
    {"unknown vehicle model",
     "{\n" BR "\"vehicles\": [{\"model\": \"truck\", \"position\": 0, \"speed\": 20}]\n}", NULL,
     "vehicles[0].model", 3, "must be one of force, sprung_mass, quarter_car"},
    {"half car without its keys",
     "{\n" BR "\"vehicles\": [{\"model\": \"half_car\", \"position\": 0, \"speed\": 20}]\n}", NULL,
     "vehicles[0].body_mass", 3, "is required"},
    {"key of another vehicle model",
     SPRUNG("\"frequency\": 2, \"damping_ratio\": 0.1,\n\"axle_mass\": 100"), NULL,
     "vehicles[0].axle_mass", 5, "unknown key"},
    {"sprung_mass mixing pairs", SPRUNG("\"stiffness\": 1e6, \"damping\": 1e3,\n\"frequency\": 2"),
     NULL, "vehicles[0].frequency", 5, "not a mix"},
    {"sprung_mass half a pair", SPRUNG("\"stiffness\": 1e6"), NULL, "vehicles[0].damping", 3,
     "required"},
    {"vehicle never moves",
     "{\n" BR "\"vehicles\": [{\"model\": \"force\", \"mass\": 1, \"position\": 0,\n"
     "\"speed\": 0}]\n}",
     NULL, "vehicles[0].speed", 4, "never moves"},
    {"vehicles empty", "{\n" BR "\"vehicles\": []\n}", NULL, "vehicles", 3, "at least one"},
    {"platoon count 0", WITH("\"platoon\": {\"count\": 0, \"spacing\": 10}"), NULL, "platoon.count",
     4, ">= 1"},
    {"platoon of two vehicles",
     "{\n" BR "\"vehicles\": [{\"model\": \"force\", \"mass\": 1, \"position\": 0, \"speed\": 2},\n"
     "{\"model\": \"force\", \"mass\": 1, \"position\": -4, \"speed\": 2}],\n"
     "\"platoon\": {\"count\": 3, \"spacing\": 10}\n}",
     NULL, "platoon", 5, "exactly one"},
    {"unknown road class",
     WITH("\"road\": {\"profile\": \"iso8608\",\n\"class\": \"J\", \"seed\": 1}"), NULL,
     "road.class", 5, "A, B, C"},
    {"road seed 1.5", WITH("\"road\": {\"profile\": \"iso8608\", \"class\": \"A\", \"seed\": 1.5}"),
     NULL, "road.seed", 4, "integer"},
    {"unknown road profile", WITH("\"road\": {\"profile\": \"bumpy\"}"), NULL, "road.profile", 4,
     "smooth, bump"},
    {"bump without height", WITH("\"road\": {\"profile\": \"bump\", \"at\": 3, \"length\": 1}"),
     NULL, "road.height", 4, "required"},
    {"bump key on smooth road", WITH("\"road\": {\"height\": 0.1}"), NULL, "road.height", 4,
     "unknown key"},
    {"feature with an unknown key",
     WITH("\"road\": {\"features\": [{\"profile\": \"pothole\", \"at\": 3, \"length\": 1,\n"
          "\"depth\": 0.1}]}"),
     NULL, "road.features[0].depth", 5, "unknown key"},
    {"negative patch", WITH("\"road\": {\"patch\": -0.1}"), NULL, "road.patch", 4, ">= 0"},
    {"unknown contact law", WITH("\"contact\": \"sticky\""), NULL, "contact", 4, "bilateral"},
    {"point outside span", WITH("\"simulate\": {\"points\": [5,\n25]}"), NULL, "simulate.points[1]",
     5, "[0, 20]"},
    {"output_step 0", WITH("\"simulate\": {\"output_step\": 0}"), NULL, "simulate.output_step", 4,
     "> 0"},
    {"unknown simulate key", WITH("\"simulate\": {\"durtion\": 1}"), NULL, "simulate.durtion", 4,
     "unknown key"},
    {"unknown compute name", WITH("\"analyze\": {\"compute\": [\"eig\",\n\"h3\"]}"), NULL,
     "analyze.compute[1]", 5, "h2, hinf"},
    {"bad input channel", WITH("\"analyze\": {\"inputs\": [\"x\"]}"), NULL, "analyze.inputs[0]", 4,
     "unknown input"},
    {"input contact out of range", WITH("\"analyze\": {\"inputs\": [\"d2\"]}"), NULL,
     "analyze.inputs[0]", 4, "1..1"},
    {"bad output channel", WITH("\"analyze\": {\"outputs\": [\"w@\"]}"), NULL, "analyze.outputs[0]",
     4, "unknown output"},
    {"output point outside span", WITH("\"analyze\": {\"outputs\": [\"W\", \"w@30\"]}"), NULL,
     "analyze.outputs[1]", 4, "outside the span"},
    {"analyze modes above bridge modes", WITH("\"analyze\": {\"modes\": 4}"), NULL, "analyze.modes",
     4, "<= 3"},
    {"negative analysis speed", WITH("\"analyze\": {\"speeds\": [-20]}"), NULL, "analyze.speeds[0]",
     4, "> 0"},
    {"grid count 0", WITH("\"analyze\": {\"grid\": {\"count\": 0}}"), NULL, "analyze.grid.count", 4,
     ">= 1"},
    {"rate reversed", WITH("\"analyze\": {\"rate\": [1, -1]}"), NULL, "analyze.rate", 4,
     "lo <= hi"},
    {"tune not an object", WITH("\"tune\": [1]"), NULL, "tune", 4, "object"},
    {"empty name", WITH("\"name\": \"\""), NULL, "name", 4, "empty"},
    {"--set unknown key", WITH("\"gravity\": 9.81"), "bridge.lenght=20", "bridge.lenght", 0,
     "(from --set)"},
    {"--set bad value", WITH("\"gravity\": 9.81"), "vehicles[0].speed=fast", "vehicles[0].speed", 0,
     "must be a number (got a string) (from --set)"},
    {"--set non-finite value", WITH("\"gravity\": 9.81"), "gravity=-1e999", "gravity", 0, "finite"},
    {"--set missing element", WITH("\"gravity\": 9.81"), "vehicles[3].speed=1", "vehicles[3]", 0,
     "no such element"},
    {"--set through a number", WITH("\"gravity\": 9.81"), "gravity.x=1", "gravity", 0,
     "not an object"},
    {"--set index into an object", WITH("\"gravity\": 9.81"), "bridge[0]=1", "bridge", 0,
     "not an array"},
    {"--set without =", WITH("\"gravity\": 9.81"), "gravity", "", 0, "PATH=VALUE"},
    {"--set bad path", WITH("\"gravity\": 9.81"), "vehicles[x].speed=1", "vehicles[x].speed", 0,
     "bad path"},
    {"--set creates an unknown section", WITH("\"gravity\": 9.81"), "simulat.duration=2", "simulat",
     0, "unknown key"},
};

static void test_bad_scenarios(void **state)
{
    (void)state;
    int failures = 0;
    for (size_t i = 0; i < sizeof BAD / sizeof BAD[0]; i++) {
        const bad_case *b = &BAD[i];
        failures += expect_bad_scenario(i, b->what, b->text, "<bad>", b->set, b->path, b->line, b->msg);
    }
    assert_int_equal(failures, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_full),
        cmocka_unit_test(test_defaults),
        cmocka_unit_test(test_reverse_platoon),
        cmocka_unit_test(test_set),
        cmocka_unit_test(test_strip_comments),
        cmocka_unit_test(test_comments_in_scenario),
        cmocka_unit_test(test_lines),
        cmocka_unit_test(test_truncations),
        cmocka_unit_test(test_table_and_load),
        cmocka_unit_test(test_error_format),
        cmocka_unit_test(test_bad_scenarios),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
