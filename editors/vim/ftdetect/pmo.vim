au BufRead,BufNewFile *.pmo setfiletype pmo
