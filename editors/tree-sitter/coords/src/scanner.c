// The external scanner of the coordinate language (.coords): words, labels, comments and
// bad characters, by skel's lexer rules (../../common/scanner.h).

#include "../../common/scanner.h"

// The order of `externals` in grammar.js.
enum TokenType {
  NAME,
  LABEL,
  NUMBER,
  INVALID,
  BEGIN,
  END,
  AXIS,
  COMMENT,
  UNTERMINATED_COMMENT,
};

SKEL_STATELESS_SCANNER(skel_coords)

// A name token, or the keyword `axis` where the grammar expects the clause.
static enum TokenType name_token(TSLexer *lexer, const SkelWord *word, const bool *valid_symbols) {
  if (skel_word_is(word, "begin")) {
    return BEGIN;
  }
  if (skel_word_is(word, "end")) {
    return END;
  }
  if (skel_colon_follows(lexer)) {
    return LABEL;
  }
  return valid_symbols[AXIS] && skel_word_is(word, "axis") ? AXIS : NAME;
}

// Every token but `axis` is returned whatever the parse state expects, as skel's lexer does.
bool tree_sitter_skel_coords_external_scanner_scan(void *payload, TSLexer *lexer,
                                                   const bool *valid_symbols) {
  (void)payload;
  SkelWord word;
  switch (skel_scan_token(lexer, &word, false)) {
  case SKEL_FOUND_NOTHING:
    return false;
  case SKEL_FOUND_COMMENT:
    lexer->result_symbol = COMMENT;
    return true;
  case SKEL_FOUND_UNTERMINATED:
    lexer->result_symbol = UNTERMINATED_COMMENT;
    return true;
  case SKEL_FOUND_BAD_CHAR:
    lexer->result_symbol = INVALID;
    return true;
  case SKEL_FOUND_WORD:
    break;
  }
  switch (word.kind) {
  case SKEL_WORD_NUMBER:
    lexer->result_symbol = NUMBER;
    break;
  case SKEL_WORD_BAD:
    lexer->result_symbol = INVALID;
    break;
  case SKEL_WORD_NAME:
    lexer->result_symbol = name_token(lexer, &word, valid_symbols);
    break;
  }
  return true;
}
