-- Neovim 0.11+: the pmo language server for vim.lsp.config / vim.lsp.enable.
-- Put editors/nvim on 'runtimepath' (or copy this file to ~/.config/nvim/lsp/pmo.lua), then in
-- init.lua:  vim.lsp.enable('pmo')
-- See docs/editors.md.
return {
  cmd = { 'pmo', 'lsp' },
  filetypes = { 'pmo' },
  root_markers = { '.git' },
}
