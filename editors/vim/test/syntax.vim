" Checks editors/vim/syntax/pmo.vim in a real vim, headless:
"   vim -Nu NONE -i NONE -es -S editors/vim/test/syntax.vim
" (run by .ci/editors; the result goes to $VIM_TEST_OUT, a file, or else to /dev/stdout). Each case: a script, a word in it (the n-th one), the syntax group the
" word must have ('' for none). Exits non-zero with the failures listed.
let s:root = fnamemodify(expand('<sfile>:p'), ':h:h')
execute 'set runtimepath^=' . fnameescape(s:root)
set encoding=utf-8
syntax on
filetype on

let s:cases = [
  \ ['move seam time_optimal;', 'move', 1, 'pmoStatement'],
  \ ['move seam time_optimal;', 'time_optimal', 1, 'pmoProfile'],
  \ ['move seam constant_energy max;', 'max', 1, 'pmoProfile'],
  \ ['move seam speed 40 mm/s clamp;', 'clamp', 1, 'pmoClamp'],
  \ ['move seam time_optimal blend 0.5 mm;', 'blend', 1, 'pmoBlend'],
  \ ['move seam speed 40 mm/s clamp blend 1 mm;', 'blend', 1, 'pmoBlend'],
  \ ['robot puma560 { blend 0.5 mm; }', 'blend', 1, 'pmoSettingRobot'],
  \ ['let blend = 1 mm;', 'blend', 1, ''],
  \ ['move seam speed |s| 40 mm/s + s / 1 s;', 'speed', 1, 'pmoProfile'],
  \ ['goto by (0 deg, 5 deg, 0 deg);', 'goto', 1, 'pmoStatement'],
  \ ['goto by (0 deg, 5 deg, 0 deg);', 'by', 1, 'pmoStatement'],
  \ ['wait 500 ms;', 'wait', 1, 'pmoStatement'],
  \ ['wait 500 ms;', '500', 1, 'pmoQuantity'],
  \ ['home;', 'home', 1, 'pmoStatement'],
  \ ['path p { from (1 mm, 2 mm); line to (3 mm, 4 mm); }', 'path', 1, 'pmoBlock'],
  \ ['path p { from (1 mm, 2 mm); line to (3 mm, 4 mm); }', 'p', 1, 'pmoBlockName'],
  \ ['path p { from (1 mm, 2 mm); line to (3 mm, 4 mm); }', 'from', 1, 'pmoStatement'],
  \ ['path p { from (1 mm, 2 mm); line to (3 mm, 4 mm); }', 'line', 1, 'pmoStatement'],
  \ ['    arc to (6 mm, 2 mm) radius 250 mm cw;', 'radius', 1, 'pmoMotionWord'],
  \ ['    arc to (6 mm, 2 mm) radius 250 mm cw;', 'cw', 1, 'pmoDirection'],
  \ ['    arc to (6 mm, 2 mm) via (3 mm, 3 mm);', 'via', 1, 'pmoMotionWord'],
  \ ['let line = 3; line = line + 1;', 'line', 1, ''],
  \ ['let line = 3; line = line + 1;', 'line', 2, ''],
  \ ['let speed = 40 mm/s;', 'speed', 1, ''],
  \ ['let a = 1 rad/s^2 + 30° + 3 m² + 2 N·m + 5 µm;', 'rad', 1, 'pmoQuantity'],
  \ ['let a = 1 rad/s^2 + 30° + 3 m² + 2 N·m + 5 µm;', '°', 1, 'pmoQuantity'],
  \ ['let a = 1 rad/s^2 + 30° + 3 m² + 2 N·m + 5 µm;', 'm²', 1, 'pmoQuantity'],
  \ ['let a = 1 rad/s^2 + 30° + 3 m² + 2 N·m + 5 µm;', 'µm', 1, 'pmoQuantity'],
  \ ['let a = 2 in; let b = 3 in list;', 'in', 1, 'pmoQuantity'],
  \ ['let a = 2 in; let b = 3 in list;', 'in', 2, 'pmoRhai'],
  \ ['robot puma560 { elbow up; joint 2 { vmax 0.5 rad/s; } }', 'robot', 1, 'pmoBlock'],
  \ ['robot puma560 { elbow up; joint 2 { vmax 0.5 rad/s; } }', 'puma560', 1, 'pmoBlockName'],
  \ ['robot puma560 { elbow up; joint 2 { vmax 0.5 rad/s; } }', 'elbow', 1, 'pmoSettingRobot'],
  \ ['robot puma560 { elbow up; joint 2 { vmax 0.5 rad/s; } }', 'up', 1, 'pmoValue'],
  \ ['robot puma560 { elbow up; joint 2 { vmax 0.5 rad/s; } }', 'joint', 1, 'pmoGroupRobot'],
  \ ['robot puma560 { elbow up; joint 2 { vmax 0.5 rad/s; } }', 'vmax', 1, 'pmoSettingJoint'],
  \ ['robot puma560 { plane x = -149.09 mm; home (90 deg, -90 deg, 180 deg); }', 'x', 1, 'pmoAxisWord'],
  \ ['robot puma560 { plane x = -149.09 mm; home (90 deg, -90 deg, 180 deg); }', 'home', 1, 'pmoSettingRobot'],
  \ ['card pcl832 { dda 15 ms; axis 2 { joint 2; gear 107.36; invert; } }', 'dda', 1, 'pmoSettingCard'],
  \ ['card pcl832 { dda 15 ms; axis 2 { joint 2; gear 107.36; invert; } }', 'axis', 1, 'pmoGroupCard'],
  \ ['card pcl832 { dda 15 ms; axis 2 { joint 2; gear 107.36; invert; } }', 'joint', 1, 'pmoSettingAxis'],
  \ ['card pcl832 { dda 15 ms; axis 2 { joint 2; gear 107.36; invert; } }', 'invert', 1, 'pmoSettingAxis'],
  \ ['let gain = 8; let dda = 2;', 'gain', 1, ''],
  \ ['card.axis(2).gain = 16;', 'gain', 1, 'pmoAssignment'],
  \ ['robot.elbow = down;', 'down', 1, 'pmoAssignValue'],
  \ ['let s = "move p cruise;"; // move', 'move', 1, 'pmoString'],
  \ ['let s = "move p cruise;"; // move', 'move', 2, 'pmoComment'],
  \ ['/* a /* nested */ still */ let x = 1;', 'still', 1, 'pmoBlockComment'],
  \ ['/* a /* nested */ still */ let x = 1;', 'let', 1, 'pmoRhai'],
  \ ['let t = `at ${here}`; let r = #"raw "q""#;', 'here', 1, 'pmoValueAtHand'],
  \ ['let t = `at ${here}`; let r = #"raw "q""#;', 'q', 1, 'pmoRawString'],
  \ ['fn zigzag(n, w) { z }', 'zigzag', 1, 'pmoFunction'],
  \ ]

" the column (1-based, bytes) of the n-th whole-word `word` in `text`
function! s:Col(text, word, n) abort
  let pat = (a:word =~# '^\w' ? '\<' : '') . '\V' . escape(a:word, '\') . '\m' . (a:word =~# '\w$' ? '\>' : '')
  let start = 0
  for i in range(a:n)
    let col = match(a:text, pat, start)
    if col < 0
      return -1
    endif
    let start = col + 1
  endfor
  return col + 1
endfunction

let s:out = empty($VIM_TEST_OUT) ? '/dev/stdout' : $VIM_TEST_OUT
let s:failures = []
for [s:text, s:word, s:n, s:want] in s:cases
  enew!
  setlocal filetype=pmo
  call setline(1, s:text)
  syntax sync fromstart
  let s:col = s:Col(s:text, s:word, s:n)
  if s:col < 0
    call add(s:failures, printf('no %d. %s in %s', s:n, s:word, s:text))
    continue
  endif
  let s:got = synIDattr(synID(1, s:col, 1), 'name')
  if s:got !=# s:want
    call add(s:failures, printf('%s (%d.) in %s: %s, want %s', s:word, s:n, s:text, s:got ==# '' ? 'none' : s:got, s:want ==# '' ? 'none' : s:want))
  endif
endfor
" ftdetect: *.pmo is pmo
enew!
execute 'edit ' . fnameescape(tempname() . '.pmo')
if &filetype !=# 'pmo'
  call add(s:failures, 'ftdetect: a .pmo file has filetype ' . &filetype)
endif

if empty(s:failures)
  call writefile([printf('vim syntax: %d cases passed', len(s:cases))], s:out)
  qall!
else
  call writefile(['vim syntax: ' . len(s:failures) . ' of ' . len(s:cases) . ' cases failed:'] + map(s:failures, '"  " . v:val'), s:out)
  cquit!
endif
