-- *.pmo files are pmo (Neovim; Vim uses editors/vim/ftdetect/pmo.vim).
vim.filetype.add({ extension = { pmo = 'pmo' } })
