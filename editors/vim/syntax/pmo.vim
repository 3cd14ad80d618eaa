" Vim syntax file for pmo (.pmo): Rhai plus units, paths and moves.
" Install: copy editors/vim/syntax and editors/vim/ftdetect into ~/.vim/ (or a plugin manager's dir).
if exists("b:current_syntax")
  finish
endif

syn keyword pmoRhai let const fn if else switch while loop for in do until break continue return throw try catch import export as private global
syn keyword pmoBool true false this
syn match   pmoMotion "\<\(robot\|card\|path\)\>\ze\s\+\w\+\s*{"
syn match   pmoMotion "\<\(line\|arc\)\s\+to\>"
syn match   pmoMotion "\(^\|[{;}]\)\s*\zs\<\(from\|move\|goto\|wait\)\>\ze\s*[[:alnum:]_("'`-]"
syn match   pmoMotion "\(^\|[{;}]\)\s*\zs\<home\>\ze\s*\(;\|$\)"
syn keyword pmoProfile cruise time_optimal constant_energy speed
syn keyword pmoArcWord radius center via
syn keyword pmoDirection cw ccw
syn keyword pmoClamp clamp
syn keyword pmoSetting plane elbow arm resolution vmax amax alpha dda base max_pulses substep_hz dynamics_every friction_smoothing gain_divisor offset_codes dac_full_scale_v dac_bits fv_full_scale_hz fv_filter_s velocity_gain velocity_integral_s peak_current bus_voltage torque_constant armature_resistance armature_inductance axis gear encoder gain invert
syn keyword pmoValue up down auto left right

syn match   pmoNumber "\<\d[0-9_]*\(\.\d[0-9_]*\)\=\([eE][+-]\=\d\+\)\=\>"
syn match   pmoNumber "\<0x[0-9A-Fa-f_]\+\>"
syn match   pmoQuantity "-\=\<\d[0-9_]*\(\.\d[0-9_]*\)\=\([eE][+-]\=\d\+\)\=[ \t]*\(mm\|cm\|m\|um\|µm\|μm\|mrad\|rad\|deg\|°\|rev\|ms\|us\|µs\|μs\|min\|s\|kg\|g\|Hz\|rpm\|Nm\|N\|J\)\(\^-\=\d\+\)\=\([/*·]\(mm\|cm\|m\|um\|µm\|mrad\|rad\|deg\|rev\|ms\|us\|µs\|min\|s\|kg\|g\|Hz\|rpm\|Nm\|N\|J\)\(\^-\=\d\+\)\=\)*\(\w\)\@!"

syn region  pmoString start=+"+ skip=+\\.+ end=+"\|$+
syn region  pmoTemplate start=+`+ end=+`+
syn match   pmoChar "'\(\\.\|[^'\\]\)'"
syn match   pmoComment "//.*$"
syn region  pmoBlockComment start="/\*" end="\*/" contains=pmoBlockComment

hi def link pmoRhai Keyword
hi def link pmoBool Boolean
hi def link pmoMotion Statement
hi def link pmoProfile Function
hi def link pmoArcWord Keyword
hi def link pmoDirection Constant
hi def link pmoClamp Keyword
hi def link pmoSetting Identifier
hi def link pmoValue Constant
hi def link pmoNumber Number
hi def link pmoQuantity Float
hi def link pmoString String
hi def link pmoTemplate String
hi def link pmoChar Character
hi def link pmoComment Comment
hi def link pmoBlockComment Comment

let b:current_syntax = "pmo"
