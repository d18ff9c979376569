/* Text from a file inside a generated C comment (c_comment.h). */
#include "c_comment.h"

void mlpv__c_comment_text(FILE *f, const char *t)
{
    for (const char *c = t; *c; c++) {
        int ok = (*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') || (*c >= '0' && *c <= '9') ||
                 *c == '_' || *c == '.' || *c == '@';
        fputc(ok ? *c : '?', f);
    }
}
