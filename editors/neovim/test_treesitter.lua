-- Headless test of skel's tree-sitter support in Neovim (lua/skel/treesitter.lua), with the
-- parsers built by build-parsers.sh: Neovim loads each parser and parses the bundled files
-- without an error, its query engine reads every query, the highlight captures land on the
-- highlight groups they should, folds close where the queries say, and re-indenting files in
-- skelfmt's canonical layout changes nothing (and restores a flattened one).
--
-- Run from the repository root, with this folder's parser/ built:
--   nvim --headless -u NONE -c 'luafile editors/neovim/test_treesitter.lua'
-- Exits 0 when every check passes, 1 otherwise, printing 'N passed, N failed'.

local here = vim.fn.fnamemodify(debug.getinfo(1, 'S').source:sub(2), ':p:h')
local root = vim.fn.fnamemodify(here, ':h:h')
vim.opt.runtimepath:prepend(here)
vim.o.swapfile = false

local passed, failed = 0, 0
local function say(line)
  io.stdout:write(line .. '\n')
  io.stdout:flush()
end

local function check(ok, what)
  if ok then
    passed = passed + 1
    say('ok - ' .. what)
  else
    failed = failed + 1
    say('not ok - ' .. what)
  end
end

local function finish()
  say(('%d passed, %d failed'):format(passed, failed))
  vim.cmd(failed == 0 and 'qall!' or 'cquit!')
end

local ok, skel_ts = pcall(require, 'skel.treesitter')
check(ok, 'lua/skel/treesitter.lua loads')
if not ok then
  say(tostring(skel_ts))
  return finish()
end
skel_ts.setup()

local function open(path)
  local full = path:sub(1, 1) == '/' and path or root .. '/' .. path
  vim.cmd('edit! ' .. vim.fn.fnameescape(full))
  return vim.api.nvim_get_current_buf()
end

local function get_query(lang, name)
  if vim.treesitter.query.get then
    return vim.treesitter.query.get(lang, name)
  end
  return vim.treesitter.query.get_query(lang, name)
end

-- Each language: its filetype, a clean file, and its queries.
local files = {
  { 'skel', 'skel', 'skeletons/human.skel' },
  { 'skel-coords', 'skel_coords', 'skeletons/human.coords' },
  { 'skel-moves', 'skel_moves', 'skeletons/human-wave.moves' },
}
for _, f in ipairs(files) do
  local filetype, lang, path = f[1], f[2], f[3]
  local bufnr = open(path)
  check(vim.bo[bufnr].filetype == filetype, path .. ': filetype ' .. filetype)
  check(skel_ts.load(lang), lang .. ': the parser loads from runtimepath')
  local tree = vim.treesitter.get_parser(bufnr, lang):parse()[1]
  check(not tree:root():has_error(), path .. ': parses without an error')
  for _, name in ipairs({ 'highlights', 'folds', 'indents', 'locals' }) do
    local qok, query = pcall(get_query, lang, name)
    check(qok and query ~= nil, lang .. ': queries/' .. lang .. '/' .. name .. '.scm parses')
  end
  check(vim.treesitter.highlighter.active[bufnr] ~= nil, path .. ': highlighting is on')
  check(vim.bo[bufnr].indentexpr:find('skel.treesitter', 1, true) ~= nil, path .. ': indentexpr is set')
  check(vim.wo.foldexpr:find('skel.treesitter', 1, true) ~= nil, path .. ': foldexpr is set')
end

-- The highlight groups the captures at (row, col) (0-based) lead to, as the highlighter maps
-- them, each resolved through its links (as `group` below is: Keyword to Statement, say).
local function groups_at(bufnr, lang, row, col)
  local highlighter = vim.treesitter.highlighter.active[bufnr]
  local query = highlighter:get_query(lang)
  local root = vim.treesitter.get_parser(bufnr, lang):parse()[1]:root()
  local found = {}
  for id, node in query:query():iter_captures(root, bufnr, row, row + 1) do
    local srow, scol, erow, ecol = node:range()
    if srow <= row and row <= erow and (srow < row or scol <= col) and (row < erow or col < ecol) then
      local hl = query.hl_cache[id]
      table.insert(found, vim.fn.synIDattr(vim.fn.synIDtrans(hl), 'name'))
    end
  end
  return found
end

local function has(list, value)
  for _, v in ipairs(list) do
    if v == value then
      return true
    end
  end
  return false
end

-- Highlights: a token of each kind, and the group Neovim gives its capture.
local highlights = {
  { 'skeletons/human.skel', 'skel', 'begin body', 0, 'Keyword' },
  { 'skeletons/human.skel', 'skel', 'l_knee: x 0 135', 0, 'Function' },
  { 'skeletons/human.skel', 'skel', 'l_knee: x 0 135', 8, 'Special' }, -- the axis, @constant.builtin
  { 'skeletons/human.skel', 'skel', 'l_knee: x 0 135', 12, 'Number' },
  { 'skeletons/human.skel', 'skel', 'begin spine', 6, 'Type' },
  { 'skeletons/human.skel', 'skel', '/* Knees: hinges', 0, 'Comment' },
  { 'skeletons/human.coords', 'skel_coords', 'l_knee:', 0, 'Function' },
  { 'skeletons/human-wave.moves', 'skel_moves', 'bend r_elbow x', 2, 'Keyword' },
  { 'skeletons/human-wave.moves', 'skel_moves', 'repeat 3', 7, 'Number' },
}
for _, h in ipairs(highlights) do
  local path, lang, text, offset, group = h[1], h[2], h[3], h[4], h[5]
  local bufnr = open(path)
  local row, col
  for i, line in ipairs(vim.api.nvim_buf_get_lines(bufnr, 0, -1, false)) do
    local at = line:find(text, 1, true)
    if at then
      row, col = i - 1, at - 1 + offset
      break
    end
  end
  local groups = row and groups_at(bufnr, lang, row, col) or {}
  local resolved = vim.fn.synIDattr(vim.fn.synIDtrans(vim.fn.hlID(group)), 'name')
  check(
    has(groups, resolved),
    ('%s: %q at column %d is %s (got %s)'):format(path, text, offset, group, table.concat(groups, ', '))
  )
end

-- Folds: closing all folds in human.skel folds its top compound into one line.
do
  local bufnr = open('skeletons/human.skel')
  local lines = vim.api.nvim_buf_get_lines(bufnr, 0, -1, false)
  local body
  for i, line in ipairs(lines) do
    if line:match('^begin body') then
      body = i
    end
  end
  vim.wo.foldenable = true
  vim.cmd('normal! zM')
  check(body and vim.fn.foldclosed(body) == body, 'human.skel: begin body starts a fold')
  check(body and vim.fn.foldclosedend(body) == #lines, 'human.skel: the fold ends at its end')
  check(vim.fn.foldclosed(1) == 1, 'human.skel: the leading comment folds')
  vim.cmd('normal! zR')
end
do
  local bufnr = open('skeletons/human-wave.moves')
  local lines = vim.api.nvim_buf_get_lines(bufnr, 0, -1, false)
  local block
  for i, line in ipairs(lines) do
    if line:match('^repeat') then
      block = i
    end
  end
  vim.wo.foldenable = true
  vim.cmd('normal! zM')
  check(block and vim.fn.foldclosedend(block) == block + 3, 'human-wave.moves: a repeat block folds to its end')
end

-- Indentation: canonical files stay as they are; flattened, they come back.
local canonical = {
  'skeletons/human.skel',
  'skeletons/dragon.skel',
  'skeletons/hand.skel',
  'skeletons/human.coords',
  'skeletons/human-wave.moves',
  'skeletons/human-kneebend.moves',
}
-- And every file in $SKEL_CANONICAL_DIR: scripts/test-editors.sh puts there each of the
-- repository's skeletons and coordinate files, formatted by skelfmt.
local extra = os.getenv('SKEL_CANONICAL_DIR')
if extra and extra ~= '' then
  for _, file in ipairs(vim.fn.glob(extra .. '/*', false, true)) do
    table.insert(canonical, file)
  end
  check(#canonical > 20, ('%d canonical files to re-indent'):format(#canonical))
end
for _, path in ipairs(canonical) do
  local bufnr = open(path)
  vim.bo[bufnr].shiftwidth = 2
  vim.bo[bufnr].expandtab = true
  local before = vim.api.nvim_buf_get_lines(bufnr, 0, -1, false)
  vim.cmd('silent normal! gg=G')
  local after = vim.api.nvim_buf_get_lines(bufnr, 0, -1, false)
  local first
  for i = 1, math.max(#before, #after) do
    if before[i] ~= after[i] then
      first = i
      break
    end
  end
  check(
    first == nil,
    path .. ': gg=G changes nothing'
      .. (first and (' (line %d: %q became %q)'):format(first, before[first] or '', after[first] or '') or '')
  )
  -- Flatten every line that is not inside a comment, and re-indent.
  local tree = vim.treesitter.get_parser(bufnr, skel_ts.languages[vim.bo[bufnr].filetype]):parse()[1]
  local in_comment = {}
  local comments = get_query(skel_ts.languages[vim.bo[bufnr].filetype], 'folds')
  for _, node in comments:iter_captures(tree:root(), bufnr, 0, -1) do
    if node:type() == 'comment' then
      local srow, _, erow = node:range()
      for r = srow + 1, erow do
        in_comment[r] = true
      end
    end
  end
  local flat = {}
  for i, line in ipairs(before) do
    flat[i] = in_comment[i - 1] and line or (line:gsub('^%s+', ''))
  end
  vim.api.nvim_buf_set_lines(bufnr, 0, -1, false, flat)
  vim.cmd('silent normal! gg=G')
  local restored = vim.api.nvim_buf_get_lines(bufnr, 0, -1, false)
  check(vim.deep_equal(restored, before), path .. ': gg=G on the flattened file restores it')
  vim.cmd('edit!')
end

finish()
