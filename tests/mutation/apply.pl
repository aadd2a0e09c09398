#!/usr/bin/perl
# tests/mutation/apply.pl — reads tests/mutation/mutants.txt (format in its header).
#   apply.pl MUTANTS list                 one line per mutant: ID<TAB>FILE<TAB>TESTS<TAB>what
#   apply.pl MUTANTS check ROOT           every substitution of every mutant occurs exactly once in ROOT
#   apply.pl MUTANTS apply ROOT ID        applies mutant ID to the files under ROOT
# Exit status 2 (and one line on stderr per problem) when a mutant does not apply exactly once.
use strict;
use warnings;

my ($file, $cmd, $root, $want) = @ARGV;
die "usage: apply.pl MUTANTS list|check ROOT|apply ROOT ID\n" unless $file && $cmd;
open(my $fh, '<', $file) or die "apply.pl: cannot read $file\n";
my @m;    # {id, file, tests, what, subs => [[old, new], ...]}
my ($cur, $state, $old, $new) = (undef, '', '', '');
while (my $l = <$fh>) {
    if ($state eq 'old') {
        if ($l eq "===\n") { $state = 'new'; next; }
        $old .= $l; next;
    }
    if ($state eq 'new') {
        if ($l eq ">>>\n") { push @{$cur->{subs}}, [$old, $new]; $state = ''; next; }
        $new .= $l; next;
    }
    if ($l =~ /^@@ (\S+) (\S+) \| (.*)$/) {
        $cur = {id => $1, file => $2, tests => $3, what => '', subs => []};
        push @m, $cur;
    } elsif ($cur && $l =~ /^# (.*)$/ && !@{$cur->{subs}}) {
        $cur->{what} .= ($cur->{what} ? ' ' : '') . $1;
    } elsif ($cur && $l eq "<<<\n") {
        ($state, $old, $new) = ('old', '', '');
    }
}
close $fh;
die "apply.pl: $file: unterminated substitution\n" if $state;

sub count_in {
    my ($text, $s) = @_;
    my $n = 0, my $pos = 0;
    while (($pos = index($text, $s, $pos)) >= 0) { $n++; $pos += length $s; }
    return $n;
}
sub slurp { my $p = shift; open(my $f, '<', $p) or return undef; local $/; my $t = <$f>; close $f; return $t; }

if ($cmd eq 'list') {
    print join("\t", $_->{id}, $_->{file}, $_->{tests}, $_->{what}), "\n" for @m;
    exit 0;
}
die "apply.pl: $cmd needs ROOT\n" unless $root;
my $bad = 0;
for my $x (@m) {
    next if $cmd eq 'apply' && $x->{id} ne $want;
    my $path = "$root/$x->{file}";
    my $text = slurp($path);
    if (!defined $text) { print STDERR "mutant $x->{id}: $x->{file} does not exist\n"; $bad++; next; }
    my $i = 0;
    for my $s (@{$x->{subs}}) {
        $i++;
        my $n = count_in($text, $s->[0]);
        if ($n != 1) {
            print STDERR "mutant $x->{id}: substitution $i occurs $n times in $x->{file} (must be exactly once): the code moved, update tests/mutation/mutants.txt\n";
            $bad++;
            next;
        }
        my $p = index($text, $s->[0]);
        substr($text, $p, length $s->[0]) = $s->[1];
    }
    if ($cmd eq 'apply' && !$bad) {
        open(my $o, '>', $path) or die "apply.pl: cannot write $path\n";
        print $o $text;
        close $o;
    }
}
if ($cmd eq 'apply' && !grep { $_->{id} eq $want } @m) { print STDERR "apply.pl: no mutant $want\n"; exit 2; }
exit($bad ? 2 : 0);
