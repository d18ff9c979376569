/* Private: text from a file inside a generated C comment (the headers of synth/io). */
#ifndef MLPV_C_COMMENT_H
#define MLPV_C_COMMENT_H

#include <stdio.h>

/* t with every character but letters, digits and "_.@" written as '?': nothing can end the
 * comment, start a line of code or a preprocessor directive, or hide a trigraph. */
void mlpv__c_comment_text(FILE *f, const char *t);

#endif
