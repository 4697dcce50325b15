-- Tree-sitter for skel's three languages in Neovim, on Neovim's own API (no nvim-treesitter
-- needed): syntax highlighting, folds and indentation from the grammars of
-- editors/tree-sitter and the queries in editors/neovim/queries. Neovim 0.7 and later.
--
-- With editors/neovim on 'runtimepath' and its parsers built (`sh build-parsers.sh`, which
-- writes parser/skel.so, parser/skel_coords.so, parser/skel_moves.so):
--
--   require('skel.treesitter').setup()                    -- all three
--   require('skel.treesitter').setup({ fold = false })    -- options: highlight, fold, indent
--
-- A language whose parser is missing is left as it was, with one message. Users of
-- nvim-treesitter can install the parsers with it instead (editors/neovim/README.md); this
-- module then still works, and its highlighting is the same (it is Neovim's own).

local M = {}

-- Filetype -> tree-sitter language (the parser's name).
M.languages = { skel = 'skel', ['skel-coords'] = 'skel_coords', ['skel-moves'] = 'skel_moves' }

local extensions = { skel = 'skel', coords = 'skel-coords', moves = 'skel-moves' }

local defaults = { highlight = true, fold = true, indent = true }

local ts = vim.treesitter

local function get_query(lang, name)
  if ts.query.get then -- 0.9 and later
    return ts.query.get(lang, name)
  end
  return ts.query.get_query(lang, name)
end

--- Loads the parser of `lang` from 'runtimepath' (parser/<lang>.so); false if there is none.
function M.load(lang)
  if ts.language.add then -- 0.10 and later: returns nil and a message on failure
    local ok, loaded = pcall(ts.language.add, lang)
    return ok and loaded ~= nil and loaded ~= false
  end
  local require_language = ts.language.require_language or ts.require_language
  return (pcall(require_language, lang))
end

local function root_of(bufnr, lang)
  return ts.get_parser(bufnr, lang):parse()[1]:root()
end

--- Node ids of the captures of query `name` in the buffer, by capture name.
local function captures_by_name(bufnr, lang, name)
  local query = get_query(lang, name)
  local found = {}
  if not query then
    return found
  end
  for id, node in query:iter_captures(root_of(bufnr, lang), bufnr, 0, -1) do
    local capture = query.captures[id]
    found[capture] = found[capture] or {}
    found[capture][node:id()] = node
  end
  return found
end

-- Folds: the `@fold` nodes that span lines, as 'foldexpr' levels, computed once per change.
local fold_cache = {}

local function fold_levels(bufnr, lang)
  local starts, stops = {}, {}
  for _, node in pairs(captures_by_name(bufnr, lang, 'folds').fold or {}) do
    local srow, _, erow, ecol = node:range()
    if ecol == 0 and erow > srow then
      erow = erow - 1 -- a node that ends at the start of a line ends on the line before
    end
    if erow > srow then
      starts[srow] = (starts[srow] or 0) + 1
      stops[erow] = (stops[erow] or 0) + 1
    end
  end
  local levels, level = {}, 0
  for row = 0, vim.api.nvim_buf_line_count(bufnr) - 1 do
    local opened, closed = starts[row] or 0, stops[row] or 0
    level = level + opened
    if opened > 0 then
      levels[row + 1] = '>' .. level
    elseif closed > 0 then
      levels[row + 1] = '<' .. level
    else
      levels[row + 1] = tostring(level)
    end
    level = level - closed
  end
  return levels
end

--- 'foldexpr' for the three languages: `v:lua.require'skel.treesitter'.foldexpr(v:lnum)`.
function M.foldexpr(lnum)
  local bufnr = vim.api.nvim_get_current_buf()
  local lang = M.languages[vim.bo[bufnr].filetype]
  if not lang then
    return '0'
  end
  local tick = vim.api.nvim_buf_get_changedtick(bufnr)
  local cached = fold_cache[bufnr]
  if not cached or cached.tick ~= tick then
    cached = { tick = tick, levels = fold_levels(bufnr, lang) }
    fold_cache[bufnr] = cached
  end
  return cached.levels[lnum] or '0'
end

--- The indentation of line `lnum` (1-based), in levels, by the rules of nvim-treesitter's
--- indent queries, of which the grammars use @indent.begin, @indent.branch and
--- @indent.ignore: one level for each @indent.begin node that spans lines and holds the
--- line without starting on it, counted once per line those nodes start on; one level less
--- for a line that starts with an @indent.branch node (`end`, `)`); a line inside an
--- @indent.ignore node (a comment's own lines) keeps its indentation (nil).
local function indent_level(bufnr, lang, lnum)
  local q = captures_by_name(bufnr, lang, 'indents')
  local begins, branches, ignored = q['indent.begin'] or {}, q['indent.branch'] or {}, q['indent.ignore'] or {}
  local row = lnum - 1
  local line = vim.api.nvim_buf_get_lines(bufnr, row, row + 1, false)[1] or ''
  local col = #line:match('^%s*')
  local node = root_of(bufnr, lang):descendant_for_range(row, col, row, col)
  local level, counted = 0, {}
  while node do
    local srow, _, erow = node:range()
    local id = node:id()
    if ignored[id] and srow < row and row <= erow then
      return nil
    end
    if not counted[srow] then
      if branches[id] and srow == row then
        level = level - 1
        counted[srow] = true
      elseif begins[id] and srow ~= row and srow ~= erow then
        level = level + 1
        counted[srow] = true
      end
    end
    node = node:parent()
  end
  return math.max(level, 0)
end

--- 'indentexpr' for the three languages: `v:lua.require'skel.treesitter'.indentexpr(v:lnum)`.
function M.indentexpr(lnum)
  local bufnr = vim.api.nvim_get_current_buf()
  local lang = M.languages[vim.bo[bufnr].filetype]
  if not lang then
    return -1
  end
  local level = indent_level(bufnr, lang, lnum)
  if not level then
    return -1
  end
  return level * vim.fn.shiftwidth()
end

--- Turns on what `opts` asks for in a buffer of one of the three filetypes. Returns false
--- if its parser is missing.
function M.attach(bufnr, opts)
  opts = vim.tbl_extend('force', defaults, M.options or {}, opts or {})
  bufnr = (bufnr == nil or bufnr == 0) and vim.api.nvim_get_current_buf() or bufnr
  local lang = M.languages[vim.bo[bufnr].filetype]
  if not lang or not M.load(lang) then
    return false
  end
  if opts.highlight then
    if ts.start then -- 0.8 and later
      ts.start(bufnr, lang)
    else
      ts.highlighter.new(ts.get_parser(bufnr, lang))
    end
  end
  if opts.indent then
    vim.bo[bufnr].indentexpr = "v:lua.require'skel.treesitter'.indentexpr(v:lnum)"
    -- Re-indent a line when `end` is typed at its start.
    vim.bo[bufnr].indentkeys = '0=end,!^F,o,O'
  end
  if opts.fold then
    for _, win in ipairs(vim.fn.win_findbuf(bufnr)) do
      vim.wo[win].foldmethod = 'expr'
      vim.wo[win].foldexpr = "v:lua.require'skel.treesitter'.foldexpr(v:lnum)"
      -- Folds are there (zc, zM) but none is closed when a file opens.
      vim.wo[win].foldenable = false
    end
  end
  return true
end

function M.setup(opts)
  M.options = vim.tbl_extend('force', defaults, opts or {})
  local group = vim.api.nvim_create_augroup('skel_treesitter', { clear = true })
  -- The filetypes, in case skel.lua's setup has not set them (setfiletype sets one once).
  for ext, ft in pairs(extensions) do
    vim.api.nvim_create_autocmd({ 'BufRead', 'BufNewFile' }, {
      group = group,
      pattern = '*.' .. ext,
      command = 'setfiletype ' .. ft,
    })
  end
  local warned = {}
  vim.api.nvim_create_autocmd('FileType', {
    group = group,
    pattern = vim.tbl_keys(M.languages),
    callback = function(args)
      if not M.attach(args.buf) and not warned[args.match] then
        warned[args.match] = true
        vim.notify(
          ('skel: no tree-sitter parser for %s on runtimepath (run editors/neovim/build-parsers.sh)'):format(
            M.languages[args.match]
          ),
          vim.log.levels.WARN
        )
      end
    end,
  })
end

return M
