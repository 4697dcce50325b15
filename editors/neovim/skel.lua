-- skel for Neovim: filetype detection for skeletons (.skel), coordinate files (.coords) and
-- movement scripts (.moves), and the skel-lsp language server, without nvim-lspconfig.
--
-- Works on Neovim 0.7 (Debian 12's), which has only vim.lsp.start_client, and on 0.8 and
-- later, which have vim.lsp.start. Put this file at ~/.config/nvim/lua/skel.lua and add to
-- init.lua:
--
--   require('skel').setup()                          -- skel-lsp from PATH
--   require('skel').setup({ cmd = { '/path/to/skel-lsp' }, format_on_save = true })
--
-- Options: cmd (the server command, a list), root_markers (files or folders that mark a
-- project's root; the file's folder otherwise), format_on_save (false), on_attach
-- (function(client, bufnr)).

local M = {}

M.filetypes = { skel = 'skel', coords = 'skel-coords', moves = 'skel-moves' }

local defaults = {
  cmd = { 'skel-lsp' },
  root_markers = { '.git' },
  format_on_save = false,
  on_attach = nil,
}

local uv = vim.uv or vim.loop

--- The nearest folder at or above `dir` that holds one of `markers`, or `dir` itself.
local function find_root(dir, markers)
  local current = dir
  while current and current ~= '' do
    for _, marker in ipairs(markers) do
      if uv.fs_stat(current .. '/' .. marker) then
        return current
      end
    end
    local parent = vim.fn.fnamemodify(current, ':h')
    if parent == current then
      break
    end
    current = parent
  end
  return dir
end

local function format(bufnr)
  if vim.lsp.buf.format then -- 0.8 and later
    vim.lsp.buf.format({ bufnr = bufnr, name = 'skel-lsp', timeout_ms = 2000 })
  else -- 0.7
    vim.lsp.buf.formatting_sync(nil, 2000)
  end
end

--- Clients started by start_client on 0.7, by root folder (vim.lsp.start reuses its own).
local clients = {}

--- Starts skel-lsp for a buffer, or attaches the buffer to the one already running for its
--- root folder. Returns the client id.
function M.attach(bufnr, opts)
  opts = vim.tbl_extend('force', defaults, M.options or {}, opts or {})
  bufnr = (bufnr == nil or bufnr == 0) and vim.api.nvim_get_current_buf() or bufnr
  local file = vim.api.nvim_buf_get_name(bufnr)
  local dir = file ~= '' and vim.fn.fnamemodify(file, ':p:h') or vim.fn.getcwd()
  local root = find_root(dir, opts.root_markers)
  local config = {
    name = 'skel-lsp',
    cmd = opts.cmd,
    root_dir = root,
    on_attach = function(client, b)
      if opts.format_on_save then
        vim.api.nvim_create_autocmd('BufWritePre', {
          buffer = b,
          callback = function()
            format(b)
          end,
        })
      end
      if opts.on_attach then
        opts.on_attach(client, b)
      end
    end,
  }
  if vim.lsp.start then -- 0.8 and later: reuses a client with the same name and root
    return vim.lsp.start(config, { bufnr = bufnr })
  end
  local id = clients[root]
  local client = id and vim.lsp.get_client_by_id(id)
  if not client or client.is_stopped() then
    id = vim.lsp.start_client(config)
    if not id then
      vim.notify('skel: could not start ' .. table.concat(opts.cmd, ' '), vim.log.levels.ERROR)
      return nil
    end
    clients[root] = id
  end
  vim.lsp.buf_attach_client(bufnr, id)
  return id
end

function M.setup(opts)
  M.options = vim.tbl_extend('force', defaults, opts or {})
  if vim.filetype and vim.filetype.add and vim.fn.has('nvim-0.8') == 1 then
    vim.filetype.add({ extension = M.filetypes })
  end
  local group = vim.api.nvim_create_augroup('skel', { clear = true })
  -- Also on 0.7, whose Lua filetype detection is off by default (and under -u NONE).
  for ext, ft in pairs(M.filetypes) do
    vim.api.nvim_create_autocmd({ 'BufRead', 'BufNewFile' }, {
      group = group,
      pattern = '*.' .. ext,
      command = 'setfiletype ' .. ft,
    })
  end
  vim.api.nvim_create_autocmd('FileType', {
    group = group,
    pattern = { 'skel', 'skel-coords', 'skel-moves' },
    callback = function(args)
      vim.bo[args.buf].commentstring = '/* %s */'
      M.attach(args.buf)
    end,
  })
end

return M
