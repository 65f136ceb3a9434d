#!/bin/sh
# Installs scanlit's build dependencies with apt-get, but only those that
# pkg-config cannot find (and pkg-config itself when it is missing).
set -e
missing=""
command -v pkg-config >/dev/null 2>&1 || missing="pkg-config"
have() { command -v pkg-config >/dev/null 2>&1 && pkg-config --exists "$1"; }
have libpng   || missing="$missing libpng-dev"
have OpenEXR  || missing="$missing libopenexr-dev"
have libcjson || missing="$missing libcjson-dev"
have zlib     || missing="$missing zlib1g-dev"
have check    || missing="$missing check"
[ -z "$missing" ] && exit 0
echo "deps: installing$missing"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq $missing pkg-config
