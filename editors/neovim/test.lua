-- Headless check of the Neovim recipe (skel.lua) against the real skel-lsp:
--
--   nvim --headless -u NONE -c 'luafile editors/neovim/test.lua'
--
-- (nvim -l needs Neovim 0.9; Debian 12 ships 0.7.) Opens a broken skeleton, waits for
-- skel-lsp's diagnostics and checks them, checks filetype detection for .coords and that one
-- server serves both files of a figure, then exits 0 on success and 1 on any failure. The
-- server is $SKEL_LSP, or target/debug/skel-lsp in the repository.

-- vim.lsp.get_clients replaced get_active_clients in 0.10.
local get_clients = vim.lsp.get_clients or vim.lsp.get_active_clients

local function out(line)
  io.stdout:write(line .. '\n')
  io.stdout:flush()
end

local here = vim.fn.fnamemodify(debug.getinfo(1, 'S').source:sub(2), ':p:h')
local repo = vim.fn.fnamemodify(here, ':h:h')
local server = os.getenv('SKEL_LSP')
if not server or server == '' then
  server = repo .. '/target/debug/skel-lsp'
end

local failures, checks = 0, 0
local function check(ok, what)
  checks = checks + 1
  if ok then
    out('ok - ' .. what)
  else
    failures = failures + 1
    out('not ok - ' .. what)
  end
  return ok
end

local dir -- the figure's temporary folder
local format_on_save -- defined below run()

local function finish()
  for _, client in pairs(get_clients()) do
    vim.lsp.stop_client(client.id)
  end
  vim.wait(3000, function()
    return #get_clients() == 0
  end, 50)
  if dir then
    vim.fn.delete(dir, 'rf')
  end
  out(string.format('%d passed, %d failed', checks - failures, failures))
  if failures > 0 then
    vim.cmd('cquit 1')
  else
    vim.cmd('qall!')
  end
end

local function run()
  out('# Neovim ' .. tostring(vim.version().major) .. '.' .. tostring(vim.version().minor) .. '.' .. tostring(vim.version().patch)
    .. ', ' .. (vim.lsp.start and 'vim.lsp.start' or 'vim.lsp.start_client'))
  if vim.fn.executable(server) ~= 1 then
    check(false, 'skel-lsp not found at ' .. server .. ' (cargo build --bin skel-lsp, or set SKEL_LSP)')
    return
  end
  local skel = dofile(here .. '/skel.lua')
  skel.setup({ cmd = { server } })

  -- A figure whose skeleton places l_knee twice (E0204), with its coordinate file.
  dir = vim.fn.tempname()
  vim.fn.mkdir(dir, 'p')
  vim.fn.mkdir(dir .. '/.git', 'p') -- the root marker
  vim.fn.writefile({
    'l_hip: x -120 30;',
    'l_knee: x 0 135;',
    'begin body',
    '  (l_hip l_knee l_knee)',
    'end',
  }, dir .. '/leg.skel')
  vim.fn.writefile({
    'body: 0 1 0;',
    'l_hip: 0.1 0.9 0;',
    'l_knee: 0.1 0.5 0;',
  }, dir .. '/leg.coords')

  vim.cmd('edit ' .. vim.fn.fnameescape(dir .. '/leg.skel'))
  local buf = vim.api.nvim_get_current_buf()
  check(vim.bo[buf].filetype == 'skel', 'a .skel file has filetype skel (got ' .. vim.bo[buf].filetype .. ')')

  local got = vim.wait(20000, function()
    return #vim.diagnostic.get(buf) > 0
  end, 50)
  check(got, 'skel-lsp published diagnostics for the broken skeleton')
  local diagnostics = vim.diagnostic.get(buf)
  local duplicate
  for _, d in ipairs(diagnostics) do
    local code = d.code or (d.user_data and d.user_data.lsp and d.user_data.lsp.code)
    out('# ' .. tostring(code) .. ' line ' .. (d.lnum + 1) .. ':' .. (d.col + 1) .. ' ' .. d.message:gsub('\n.*', ''))
    if code == 'E0204' then
      duplicate = d
    end
  end
  check(duplicate ~= nil, 'the duplicate joint is reported as E0204')
  check(duplicate and duplicate.severity == vim.diagnostic.severity.ERROR and duplicate.lnum == 3
    and duplicate.col == 16, 'E0204 is an error at the second l_knee (line 4, column 17)')

  local ids = {}
  for _, client in pairs(get_clients()) do
    if client.name == 'skel-lsp' then
      table.insert(ids, client.id)
    end
  end
  check(#ids == 1 and vim.lsp.buf_is_attached(buf, ids[1]), 'one skel-lsp client, attached to the skeleton')

  vim.cmd('edit ' .. vim.fn.fnameescape(dir .. '/leg.coords'))
  local cbuf = vim.api.nvim_get_current_buf()
  check(vim.bo[cbuf].filetype == 'skel-coords', 'a .coords file has filetype skel-coords (got ' .. vim.bo[cbuf].filetype .. ')')
  local attached = vim.wait(5000, function()
    return ids[1] ~= nil and vim.lsp.buf_is_attached(cbuf, ids[1])
  end, 50)
  local count = 0
  for _, client in pairs(get_clients()) do
    if client.name == 'skel-lsp' then
      count = count + 1
    end
  end
  check(attached and count == 1, 'the coordinate file is served by the same client')

  -- A movement script has its filetype and the same server.
  vim.fn.writefile({ 'bend l_knee x 30' }, dir .. '/leg-kick.moves')
  vim.cmd('edit ' .. vim.fn.fnameescape(dir .. '/leg-kick.moves'))
  local mbuf = vim.api.nvim_get_current_buf()
  check(vim.bo[mbuf].filetype == 'skel-moves', 'a .moves file has filetype skel-moves (got ' .. vim.bo[mbuf].filetype .. ')')
  check(vim.wait(5000, function()
    return vim.lsp.buf_is_attached(mbuf, ids[1])
  end, 50), 'the script is served by the same client')

  format_on_save()
end

--- Format on save with Neovim's versions (b:changedtick, which skips numbers): the file
--- written must be the edited text, formatted. The server used to hold such a change for
--- 200 ms and format the text before it, and saving wrote the edit reverted, with junk.
format_on_save = function()
  local root = vim.fn.tempname()
  vim.fn.mkdir(root .. '/.git', 'p')
  local file = root .. '/fmt.skel'
  vim.fn.writefile({ 'l_knee: x 0 150;', '', 'begin body', '  (l_hip l_knee)', 'end' }, file)
  local skel = dofile(here .. '/skel.lua')
  skel.setup({ cmd = { server }, format_on_save = true })
  vim.cmd('edit ' .. vim.fn.fnameescape(file))
  local buf = vim.api.nvim_get_current_buf()
  local attached = vim.wait(10000, function()
    for _, client in pairs(get_clients()) do
      if client.name == 'skel-lsp' and vim.lsp.buf_is_attached(buf, client.id) and client.initialized ~= false then
        return true
      end
    end
    return false
  end, 50)
  check(attached, 'a client for the second project')
  vim.wait(500) -- let initialize finish
  vim.api.nvim_buf_set_lines(buf, 1, 1, false, { 'l_ankle: x -20 45;' })
  vim.api.nvim_buf_set_lines(buf, 4, 5, false, { '  (l_hip   l_knee  l_ankle)' })
  out('# changedtick ' .. vim.api.nvim_buf_get_var(buf, 'changedtick'))
  vim.cmd('write')
  local written = vim.fn.readfile(file)
  local want = { 'l_knee:  x   0 150;', 'l_ankle: x -20  45;', '', 'begin body', '  (l_hip l_knee l_ankle)', 'end' }
  check(vim.deep_equal(written, want), 'format on save writes the edit, formatted (got: ' .. table.concat(written, ' | ') .. ')')
  vim.fn.delete(root, 'rf')
end

local ok, err = pcall(run)
if not ok then
  check(false, 'the test raised an error: ' .. tostring(err))
end
finish()
