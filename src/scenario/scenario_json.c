/* Scenario JSON: comments, the line index, JSON paths and --set overrides. */
#include "scenario_impl.h"

#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const FUNC = "mlpv_scenario_parse";

static void copy_str(char *dst, size_t size, const char *src)
{
    size_t n = strlen(src);
    if (n >= size) n = size - 1;
    memcpy(dst, src, n);
    dst[n] = '\0';
}

/* ---- comments ---------------------------------------------------------------------- */

mlpv_status mlpv_json_strip_comments(char *text, mlpv_error *err)
{
    if (!text) return MLPV_FAIL(err, MLPV_EINVAL, "text is NULL");
    int line = 1;
    char *p = text;
    while (*p) {
        if (*p == '"') { /* a string: skip it untouched, escapes included */
            p++;
            while (*p && *p != '"') {
                if (*p == '\\' && p[1]) p++;
                if (*p == '\n') line++;
                p++;
            }
            if (*p) p++;
        } else if (p[0] == '/' && p[1] == '/') {
            while (*p && *p != '\n')
                *p++ = ' ';
        } else if (p[0] == '/' && p[1] == '*') {
            int start = line;
            p[0] = p[1] = ' ';
            p += 2;
            while (*p && !(p[0] == '*' && p[1] == '/')) {
                if (*p == '\n')
                    line++;
                else if (*p != '\r')
                    *p = ' ';
                p++;
            }
            if (!*p) {
                mlpv_status s = MLPV_FAIL(err, MLPV_ESCENARIO, "unterminated /* comment");
                if (err) {
                    err->path[0] = '\0';
                    err->line = start;
                }
                return s;
            }
            p[0] = p[1] = ' ';
            p += 2;
        } else {
            if (*p == '\n') line++;
            p++;
        }
    }
    return MLPV_OK;
}

/* ---- the line index ---------------------------------------------------------------- */

static int cmp_pos(const void *a, const void *b)
{
    uintptr_t x = (uintptr_t)((const mlpv__scn_pos *)a)->node;
    uintptr_t y = (uintptr_t)((const mlpv__scn_pos *)b)->node;
    return x < y ? -1 : x > y;
}

static mlpv__scn_pos *find_pos(const mlpv__scn_ctx *c, const cJSON *node)
{
    if (!c->npos || !node) return NULL;
    mlpv__scn_pos key = {node, 0, 0};
    return bsearch(&key, c->pos, c->npos, sizeof key, cmp_pos);
}

int mlpv__scn_line(const mlpv__scn_ctx *c, const cJSON *node, int key)
{
    const mlpv__scn_pos *e = find_pos(c, node);
    if (!e) return 0;
    return key ? e->key_line : e->line;
}

static int add_pos(mlpv__scn_ctx *c, const cJSON *node, int key_line, int line)
{
    if (c->npos == c->cap) {
        size_t cap = c->cap ? 2 * c->cap : 64;
        mlpv__scn_pos *p = realloc(c->pos, cap * sizeof *p);
        if (!p) return -1;
        c->pos = p;
        c->cap = cap;
    }
    c->pos[c->npos++] = (mlpv__scn_pos){node, key_line ? key_line : line, line};
    return 0;
}

/* A scanner that walks the text cJSON accepted, in step with the tree it built. */
typedef struct {
    const char *p, *end;
    int line;
} scanner;

static void scan_ws(scanner *s)
{
    while (s->p < s->end && (unsigned char)*s->p <= 32) {
        if (*s->p == '\n') s->line++;
        s->p++;
    }
}

static void scan_string(scanner *s)
{
    if (s->p < s->end && *s->p == '"') s->p++;
    while (s->p < s->end && *s->p != '"') {
        if (*s->p == '\\' && s->p + 1 < s->end) s->p++;
        if (*s->p == '\n') s->line++;
        s->p++;
    }
    if (s->p < s->end) s->p++;
}

static int scan_value(mlpv__scn_ctx *c, scanner *s, const cJSON *node, int key_line)
{
    scan_ws(s);
    if (add_pos(c, node, key_line, s->line)) return -1;
    if (s->p >= s->end) return 0;
    char open = *s->p;
    if (open == '{' || open == '[') {
        s->p++;
        for (const cJSON *ch = node->child; ch; ch = ch->next) {
            scan_ws(s);
            int kl = 0;
            if (open == '{') {
                kl = s->line;
                scan_string(s);
                scan_ws(s);
                if (s->p < s->end && *s->p == ':') s->p++;
            }
            if (scan_value(c, s, ch, kl)) return -1;
            scan_ws(s);
            if (s->p < s->end && *s->p == ',') s->p++;
        }
        scan_ws(s);
        if (s->p < s->end) s->p++; /* the closing bracket */
    } else if (open == '"') {
        scan_string(s);
    } else {
        while (s->p < s->end && (unsigned char)*s->p > 32 && *s->p != ',' && *s->p != ']' &&
               *s->p != '}')
            s->p++;
    }
    return 0;
}

mlpv_status mlpv__scn_parse_tree(mlpv__scn_ctx *c, const char *text, cJSON **out)
{
    *out = NULL;
    size_t len = strlen(text);
    const char *p = text;
    while (*p && (unsigned char)*p <= 32)
        p++;
    if (!*p) {
        mlpv_error_set(c->err, MLPV_ESCENARIO, FUNC, "empty scenario (expected a JSON object)");
        if (c->err) c->err->line = 0;
        return MLPV_ESCENARIO;
    }
    const char *end = NULL;
    /* length + 1: cJSON wants the terminating NUL inside the buffer to accept the end. */
    cJSON *root = cJSON_ParseWithLengthOpts(text, len + 1, &end, 1);
    if (!root) {
        size_t off = (end && end >= text) ? (size_t)(end - text) : 0;
        if (off > len) off = len;
        int line = 1;
        for (size_t i = 0; i < off; i++)
            line += text[i] == '\n';
        /* Point at the token, not the blanks before it. */
        const char *q = text + off;
        while (*q && (unsigned char)*q <= 32) {
            if (*q == '\n') line++;
            q++;
        }
        if (!*q) { /* cJSON stopped past the end: show the last token instead */
            const char *b = text + len;
            while (b > text && (unsigned char)b[-1] <= 32)
                b--;
            if (b > text && (b[-1] == '}' || b[-1] == ']')) {
                q = b - 1;
                line = 1;
                for (const char *t = text; t < q; t++)
                    line += *t == '\n';
            }
        }
        const char *first = text;
        while (*first == ' ' || *first == '\t' || *first == '\n' || *first == '\r')
            first++;
        char near[32];
        size_t n = 0;
        while (q[n] && q[n] != '\n' && q[n] != '\r' && n < 24) { /* printable bytes only */
            unsigned char ch = (unsigned char)q[n];
            near[n] = ch < 0x20 || ch >= 0x7f ? '?' : (char)ch;
            n++;
        }
        near[n] = '\0';
        if (*first != '{') /* not a scenario at all: quote nothing of it */
            mlpv_error_set(c->err, MLPV_ESCENARIO, FUNC,
                           "not a JSON scenario (it does not start with '{')");
        else if (n)
            mlpv_error_set(c->err, MLPV_ESCENARIO, FUNC, "JSON syntax error near '%s'", near);
        else
            mlpv_error_set(c->err, MLPV_ESCENARIO, FUNC, "JSON syntax error: unexpected end");
        if (c->err) {
            c->err->path[0] = '\0';
            c->err->line = line;
        }
        return MLPV_ESCENARIO;
    }
    scanner s = {text, text + len, 1};
    if (len >= 3 && !memcmp(text, "\xEF\xBB\xBF", 3)) s.p += 3; /* cJSON skips a BOM */
    if (scan_value(c, &s, root, 0)) {
        cJSON_Delete(root);
        return MLPV_FAIL(c->err, MLPV_ENOMEM, "scenario line index");
    }
    qsort(c->pos, c->npos, sizeof *c->pos, cmp_pos);
    *out = root;
    return MLPV_OK;
}

void mlpv__scn_ctx_free(mlpv__scn_ctx *c)
{
    if (!c) return;
    free(c->pos);
    c->pos = NULL;
    c->npos = c->cap = 0;
}

/* Forget a subtree about to be deleted (its addresses may be reused). */
static void forget_mark(mlpv__scn_ctx *c, const cJSON *node)
{
    mlpv__scn_pos *e = find_pos(c, node);
    if (e) e->node = NULL;
    for (const cJSON *ch = node->child; ch; ch = ch->next)
        forget_mark(c, ch);
}

void mlpv__scn_forget(mlpv__scn_ctx *c, const cJSON *node)
{
    forget_mark(c, node);
    size_t k = 0; /* drop the marked entries; the rest stay sorted */
    for (size_t i = 0; i < c->npos; i++)
        if (c->pos[i].node) c->pos[k++] = c->pos[i];
    c->npos = k;
}

/* ---- --set ------------------------------------------------------------------------- */

static mlpv_status set_fail(mlpv__scn_ctx *c, const char *path, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
static mlpv_status set_fail(mlpv__scn_ctx *c, const char *path, const char *fmt, ...)
{
    if (!c->err) return MLPV_ESCENARIO;
    char msg[480];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    mlpv_error_set(c->err, MLPV_ESCENARIO, FUNC, "%s (from --set)", msg);
    copy_str(c->err->path, sizeof c->err->path, path);
    c->err->line = 0;
    return MLPV_ESCENARIO;
}

/* PATH is keys joined by '.', each optionally followed by [index]es: vehicles[0].speed.
 * A missing key is created in an existing object (so it meets the same checks as the
 * file's keys: an unknown one is still rejected); a missing object on the way is created
 * too (`simulate.duration` without a simulate section); a missing array element or a
 * step through a value that is not an object/array is an error. */
mlpv_status mlpv__scn_apply_set(mlpv__scn_ctx *c, cJSON *root, const char *set)
{
    mlpv_status st = MLPV_OK;
    cJSON *val = NULL;
    const char *eq = set ? strchr(set, '=') : NULL;
    if (!eq || eq == set)
        return set_fail(c, "", "\"%s\": expected PATH=VALUE", set ? set : "(null)");
    char path[160];
    size_t plen = (size_t)(eq - set);
    if (plen >= sizeof path) return set_fail(c, "", "path too long");
    memcpy(path, set, plen);
    path[plen] = '\0';
    const char *value = eq + 1;
    val = cJSON_ParseWithOpts(value, NULL, 1);
    if (!val) val = cJSON_CreateString(value); /* not JSON: a plain string (road.profile=bump) */
    if (!val) return MLPV_FAIL(c->err, MLPV_ENOMEM, "--set value");

    cJSON *cur = root;
    char done[160] = "";
    const char *p = path;
    if (!*p) {
        st = set_fail(c, path, "empty path");
        goto done;
    }
    while (*p) {
        char key[160];
        int is_index = 0;
        long idx = 0;
        if (*p == '[') {
            is_index = 1;
            p++;
            int nd = 0;
            while (*p >= '0' && *p <= '9' && nd < 9)
                idx = idx * 10 + (*p++ - '0'), nd++;
            if (!nd || *p != ']') {
                st = set_fail(c, path,
                              "bad path (expected keys and [index], e.g. "
                              "vehicles[0].speed)");
                goto done;
            }
            p++;
        } else {
            size_t n = 0;
            while (p[n] && p[n] != '.' && p[n] != '[')
                n++;
            if (!n) {
                st = set_fail(c, path,
                              "bad path (expected keys and [index], e.g. "
                              "vehicles[0].speed)");
                goto done;
            }
            memcpy(key, p, n);
            key[n] = '\0';
            p += n;
        }
        /* after a step: '.', '[' or the end */
        int last = !*p;
        int next_is_key = 0;
        if (*p == '.') {
            p++;
            if (!*p || *p == '.' || *p == '[') {
                st = set_fail(c, path,
                              "bad path (expected keys and [index], e.g. "
                              "vehicles[0].speed)");
                goto done;
            }
            next_is_key = 1;
        } else if (*p && *p != '[') {
            st = set_fail(c, path, "bad path");
            goto done;
        }
        char here[160];
        if (is_index) {
            if (!cJSON_IsArray(cur)) {
                st = set_fail(c, done[0] ? done : path, "is not an array");
                goto done;
            }
            mlpv__scn_path_index(here, sizeof here, done, (int)idx);
            int n = cJSON_GetArraySize(cur);
            if (idx >= n) {
                st = set_fail(c, here, "no such element (%s has %d)", done[0] ? done : "it", n);
                goto done;
            }
            cJSON *item = cJSON_GetArrayItem(cur, (int)idx);
            if (last) {
                mlpv__scn_forget(c, item);
                if (!cJSON_ReplaceItemInArray(cur, (int)idx, val)) {
                    st = MLPV_FAIL(c->err, MLPV_ENOMEM, "--set");
                    goto done;
                }
                val = NULL;
                break;
            }
            cur = item;
        } else {
            mlpv__scn_path(here, sizeof here, done, key);
            if (!cJSON_IsObject(cur)) {
                st = set_fail(c, done[0] ? done : path, "is not an object (cannot set %s)", here);
                goto done;
            }
            cJSON *child = cJSON_GetObjectItemCaseSensitive(cur, key);
            if (last) {
                if (child) {
                    mlpv__scn_forget(c, child);
                    if (!cJSON_ReplaceItemInObjectCaseSensitive(cur, key, val)) {
                        st = MLPV_FAIL(c->err, MLPV_ENOMEM, "--set");
                        goto done;
                    }
                } else if (!cJSON_AddItemToObject(cur, key, val)) {
                    st = MLPV_FAIL(c->err, MLPV_ENOMEM, "--set");
                    goto done;
                }
                val = NULL;
                break;
            }
            if (!child) {
                if (!next_is_key) {
                    st = set_fail(c, here, "no such key");
                    goto done;
                }
                child = cJSON_AddObjectToObject(cur, key);
                if (!child) {
                    st = MLPV_FAIL(c->err, MLPV_ENOMEM, "--set");
                    goto done;
                }
            }
            cur = child;
        }
        memcpy(done, here, sizeof done);
    }
done:
    cJSON_Delete(val);
    return st;
}

/* ---- JSON paths ("vehicles[2].mass") ------------------------------------------------- */

void mlpv__scn_path(char *buf, size_t size, const char *parent, const char *key)
{
    char tmp[512];
    if (parent && parent[0])
        snprintf(tmp, sizeof tmp, "%.250s.%.250s", parent, key);
    else
        snprintf(tmp, sizeof tmp, "%.250s", key);
    copy_str(buf, size, tmp);
}

void mlpv__scn_path_index(char *buf, size_t size, const char *parent, int i)
{
    char tmp[512];
    snprintf(tmp, sizeof tmp, "%.250s[%d]", parent ? parent : "", i);
    copy_str(buf, size, tmp);
}
